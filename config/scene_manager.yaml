# scene_manager: what to publish and how (the scene itself comes from the `scene` parameter).
frame_id: world                # frame of every pose it publishes
build_threads: 2               # plants built in parallel (the scene does not depend on it)
markers:
  enabled: true
  lod: -1                      # level of detail drawn in rviz; -1 = each chunk's lightest
  leaves: true                 # false: skip leaves (rviz stays fluid on big orchards)
  max_triangles: 4000000       # stop adding chunks beyond this many triangles (0: no limit)

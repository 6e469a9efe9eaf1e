# A node tells the simulator it has fully handled the data stamped header.stamp
# (a rendered frame, a planned trajectory received by the controller, ...). In lockstep the
# simulator does not step past a due input until its acknowledgement arrives.
Header header
string source

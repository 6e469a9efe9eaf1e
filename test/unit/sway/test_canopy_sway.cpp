// Plants in the wind against independent truths: the oscillator's steady state against a numerical
// integration of its equation, a bare branch's frequency against Euler-Bernoulli's, the turbulence
// series' statistics against the Dryden spectrum, a whole branch against an integration with the
// full (not linearised) drag, the hierarchy, the displacement bounds, seeds, and still air.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "agri_fly/common/random.h"
#include "agri_fly/sway/canopy_sway.h"

namespace agri_fly {
namespace {

constexpr double kPi = 3.14159265358979323846;

// J x'' + c x' + K x = f(t) from rest by classical RK4 at step dt; calls sample(t, x) on every step.
void integrateOscillator(double stiffness, double inertia, double damping_ratio, const std::function<double(double)>& f,
                         double duration_s, double dt_s, const std::function<void(double, double)>& sample) {
  const double c = 2.0 * damping_ratio * std::sqrt(stiffness * inertia);
  auto accel = [&](double t, double x, double v) { return (f(t) - c * v - stiffness * x) / inertia; };
  double x = 0.0, v = 0.0;
  for (double t = 0.0; t < duration_s; t += dt_s) {
    const double k1x = v, k1v = accel(t, x, v);
    const double k2x = v + 0.5 * dt_s * k1v, k2v = accel(t + 0.5 * dt_s, x + 0.5 * dt_s * k1x, v + 0.5 * dt_s * k1v);
    const double k3x = v + 0.5 * dt_s * k2v, k3v = accel(t + 0.5 * dt_s, x + 0.5 * dt_s * k2x, v + 0.5 * dt_s * k2v);
    const double k4x = v + dt_s * k3v, k4v = accel(t + dt_s, x + dt_s * k3x, v + dt_s * k3v);
    x += dt_s / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += dt_s / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    sample(t + dt_s, x);
  }
}

// Below, at and above resonance: amplitude and phase of the integrated steady state (the last
// 20 periods, by projection on cos and sin) equal the closed form.
TEST(Oscillator, SteadyStateMatchesAnIntegrationOfItsEquation) {
  const double stiffness = 400.0, inertia = 1.0, zeta = 0.1;  // omega_n 20 rad/s
  for (const double omega : {5.0, 20.0, 45.0}) {
    const OscillatorResponse r = oscillatorResponse(stiffness, inertia, zeta, omega);
    const double period = 2.0 * kPi / omega, settle = 10.0 / (zeta * 20.0);  // transients e^-10
    const double end = settle + 20.0 * period;
    double cos_sum = 0.0, sin_sum = 0.0, count = 0.0;
    integrateOscillator(stiffness, inertia, zeta, [&](double t) { return 3.0 * std::cos(omega * t); }, end, 1e-4,
                        [&](double t, double x) {
                          if (t < settle) return;
                          cos_sum += x * std::cos(omega * t);
                          sin_sum += x * std::sin(omega * t);
                          count += 1.0;
                        });
    // x = A cos(w t - lag) = A cos(lag) cos(w t) + A sin(lag) sin(w t).
    const double a_cos = 2.0 * cos_sum / count, a_sin = 2.0 * sin_sum / count;
    EXPECT_NEAR(std::hypot(a_cos, a_sin), 3.0 * r.gain_rad_per_nm, 3e-3 * 3.0 * r.gain_rad_per_nm) << omega;
    EXPECT_NEAR(std::atan2(a_sin, a_cos), r.lag_rad, 3e-3) << omega;
  }
  // At resonance the lag is a quarter period and the gain 1 / (2 zeta K).
  const OscillatorResponse at = oscillatorResponse(stiffness, inertia, zeta, 20.0);
  EXPECT_NEAR(at.lag_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(at.gain_rad_per_nm, 1.0 / (2.0 * zeta * stiffness), 1e-12);
}

// A scene's worth of parts: a vertical trunk (part 1) with one horizontal branch (part 2) along +y,
// optionally with leaves on it.
std::vector<Part> oneBranch(double length_m, double radius_m, int leaves) {
  std::vector<Part> parts;
  Part trunk;
  trunk.id = 1;
  trunk.plant_id = 1;
  trunk.type = PartType::kTrunk;
  trunk.size_m = Eigen::Vector3f(0.3f, 0.3f, 2.0f);
  parts.push_back(trunk);
  Part branch;
  branch.id = 2;
  branch.plant_id = 1;
  branch.type = PartType::kBranch;
  branch.level = 1;
  branch.parent_id = 1;
  branch.position_m = Eigen::Vector3f(0, 0, 1.5f);
  branch.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(-0.5f * static_cast<float>(kPi), Eigen::Vector3f::UnitX()));
  branch.size_m = Eigen::Vector3f(2.0f * radius_m, 2.0f * radius_m, length_m);
  parts.push_back(branch);
  for (int i = 0; i < leaves; ++i) {
    Part leaf;
    leaf.id = static_cast<PartId>(parts.size() + 1);
    leaf.plant_id = 1;
    leaf.type = PartType::kLeaf;
    leaf.parent_id = 2;
    leaf.position_m = Eigen::Vector3f(0, static_cast<float>(length_m * (i + 1) / (leaves + 1)), 1.5f);
    leaf.size_m = Eigen::Vector3f(0.03f, 0.08f, 0.0f);
    parts.push_back(leaf);
  }
  return parts;
}

WindParams windAcrossY(double speed_mps, double intensity) {
  WindParams w;
  w.speed_mps = speed_mps;
  w.direction_deg = 0.0;  // toward +x: across a branch along +y
  w.turbulence_intensity = intensity;
  w.canopy_height_m = 4.0;
  return w;
}

// A bare uniform branch: omega_n against the Euler-Bernoulli cantilever's first root,
// 1.8751^2 sqrt(E I / (rho A L^4)) (Rayleigh's equivalent tip mass is 1.5 % stiff of it).
TEST(CanopySway, BareBranchFrequencyMatchesEulerBernoulli) {
  SwayParams params;
  for (const double length : {0.5, 1.0, 2.5}) {
    const double r = 0.01 * length;
    const CanopySway sway(oneBranch(length, r, 0), params, windAcrossY(3.0, 0.2), 1);
    const SwayMode* mode = sway.mode(2);
    ASSERT_NE(mode, nullptr);
    EXPECT_EQ(sway.mode(1), nullptr);  // the trunk does not move
    const double area = kPi * r * r, second_moment = 0.25 * kPi * std::pow(r, 4);
    const double exact = 1.8751 * 1.8751 *
                         std::sqrt(params.youngs_modulus_pa * second_moment / (params.wood_density_kgpm3 * area * std::pow(length, 4)));
    EXPECT_NEAR(mode->natural_frequency_radps / exact, 1.0, 0.02) << length;
    EXPECT_GT(mode->natural_frequency_radps, exact);  // Rayleigh's quotient bounds the root from above
  }
}

// Leaves load a branch: more mass, lower frequency, more drag.
TEST(CanopySway, LeavesLowerTheFrequencyAndRaiseTheDrag) {
  const SwayParams params;
  const CanopySway bare(oneBranch(1.5, 0.015, 0), params, windAcrossY(3.0, 0.2), 1);
  const CanopySway leafy(oneBranch(1.5, 0.015, 40), params, windAcrossY(3.0, 0.2), 1);
  EXPECT_LT(leafy.mode(2)->natural_frequency_radps, bare.mode(2)->natural_frequency_radps);
  EXPECT_GT(leafy.mode(2)->drag_moment_coefficient, bare.mode(2)->drag_moment_coefficient);
}

// The sum of sinusoids: its variance (sampled over a long time, at random instants) is the Dryden
// spectrum's over the band, (2 / pi) (atan(T w_max) - atan(T w_min)) sigma^2, and its
// autocorrelation at a lag is the band's integral of Phi(w) cos(w lag) (by fine quadrature).
TEST(Turbulence, SeriesMatchesTheDrydenSpectrumOverItsBand) {
  const double sigma = 1.3, length = 5.0, speed = 2.5, w_min = 0.1, w_max = 50.0;
  const TurbulenceSeries s = drydenSeries(sigma, length, speed, 64, w_min, w_max, 7);
  const double time_scale = length / speed;
  const double band = sigma * sigma * (2.0 / kPi) * (std::atan(time_scale * w_max) - std::atan(time_scale * w_min));
  EXPECT_NEAR(s.variance(), band, 1e-9 * band);
  auto value = [&](double t) {
    double u = 0.0;
    for (std::size_t k = 0; k < s.omega_radps.size(); ++k) u += s.amplitude_mps[k] * std::cos(s.omega_radps[k] * t + s.phase_rad[k]);
    return u;
  };
  Random rng(3);
  const int n = 200000;
  const double lag = 0.8;
  double sum2 = 0.0, lagged = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = rng.uniform(0.0, 1e6);
    const double u = value(t);
    sum2 += u * u;
    lagged += u * value(t + lag);
  }
  EXPECT_NEAR(sum2 / n, band, 0.02 * band);
  double expected = 0.0;  // integral over the band of Phi(w) cos(w lag), midpoint rule in log w
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) {
    const double lw = std::log(w_min) + (i + 0.5) * (std::log(w_max) - std::log(w_min)) / steps;
    const double w = std::exp(lw), dw = w * (std::log(w_max) - std::log(w_min)) / steps;
    const double phi = sigma * sigma * (2.0 * time_scale / kPi) / (1.0 + time_scale * time_scale * w * w);
    expected += phi * std::cos(w * lag) * dw;
  }
  EXPECT_NEAR(lagged / n, expected, 0.03 * band);
}

// A whole branch in a turbulent wind with one sinusoid: the model's bending angle over time against
// RK4 of J theta'' + c theta' + K theta = M(t) with the full quadratic drag
// M = c_d |w| w across the branch, w = (U + u'(t)) along the wind. With 5 % turbulence the
// linearisation's error is of order u'/U: a few per cent of the swing.
TEST(CanopySway, BranchSwingMatchesAnIntegrationWithTheFullDrag) {
  SwayParams params;
  params.spectrum_components = 1;
  params.min_frequency_hz = 1.0;
  params.max_frequency_hz = 1.2;  // one sinusoid at ~1.1 Hz
  const WindParams wind = windAcrossY(4.0, 0.05);
  const CanopySway sway(oneBranch(1.2, 0.012, 20), params, wind, 5);
  const SwayMode& mode = *sway.mode(2);
  const WindField field(wind);
  const double u_mean = field.meanSpeedAt(mode.joint_m.z());
  const TurbulenceSeries& s = sway.alongWind();
  const double sigma = wind.turbulence_intensity * u_mean;
  // The advected turbulence at the joint (x = 0): no delay.
  auto u = [&](double t) { return u_mean + sigma * s.amplitude_mps[0] * std::cos(s.omega_radps[0] * t + s.phase_rad[0]); };
  const double settle = 10.0 / (params.damping_ratio * mode.natural_frequency_radps);
  double worst = 0.0, swing = 0.0;
  // The branch lies along +y, the wind along +x: it bends about -z... the model's angle vector is
  // a x w = y x x = -z, so compare the z component with minus the integrated angle.
  integrateOscillator(mode.stiffness_nm_per_rad, mode.inertia_kgm2, params.damping_ratio,
                      [&](double t) { return mode.drag_moment_coefficient * u(t) * std::abs(u(t)); }, settle + 10.0, 2e-4,
                      [&](double t, double theta) {
                        if (t < settle) return;
                        const double model = -sway.ownRotationAt(2, t).z();
                        worst = std::max(worst, std::abs(model - theta));
                        swing = std::max(swing, std::abs(theta - mode.drag_moment_coefficient * u_mean * u_mean / mode.stiffness_nm_per_rad));
                      });
  ASSERT_GT(swing, 0.0);
  EXPECT_LT(worst, 0.1 * swing) << "worst " << worst << " swing " << swing;
  // No bending about the branch's own axis or sideways: the cross-wind component acts along the
  // branch (what is left is rounding, against the bend the mean wind gives).
  const double mean_bend = mode.drag_moment_coefficient * u_mean * u_mean / mode.stiffness_nm_per_rad;
  EXPECT_NEAR(sway.ownRotationAt(2, 12.3).x(), 0.0, 1e-6 * mean_bend);
  EXPECT_NEAR(sway.ownRotationAt(2, 12.3).y(), 0.0, 1e-6 * mean_bend);
}

// A moving part carries its children: a leaf's motion is its branch's times its own flutter, the
// branch turns about its joint (which stays put), and the trunk does not move.
TEST(CanopySway, ChildrenRideOnTheirParents) {
  const std::vector<Part> parts = oneBranch(1.5, 0.015, 5);
  const CanopySway sway(parts, SwayParams(), windAcrossY(6.0, 0.3), 2);
  ASSERT_TRUE(sway.moving());
  std::vector<Eigen::Isometry3f> motion;
  for (const double t : {0.0, 1.7, 33.3}) {
    sway.transformsAt(t, &motion);
    ASSERT_EQ(motion.size(), parts.size());
    EXPECT_TRUE(motion[0].isApprox(Eigen::Isometry3f::Identity()));
    EXPECT_LT((motion[1] * parts[1].position_m - parts[1].position_m).norm(), 1e-6);  // the joint stays
    const Eigen::Vector3f tip = parts[1].position_m + 1.5f * (parts[1].orientation * Eigen::Vector3f::UnitZ());
    EXPECT_GT((motion[1] * tip - tip).norm(), 1e-4) << t;  // the tip moves
    for (std::size_t i = 2; i < parts.size(); ++i) {
      const Eigen::Vector3d flutter = sway.ownRotationAt(parts[i].id, t);
      Eigen::Isometry3f own = Eigen::Isometry3f::Identity();
      if (flutter.norm() > 0) {
        own.linear() = Eigen::AngleAxisf(static_cast<float>(flutter.norm()), flutter.normalized().cast<float>()).toRotationMatrix();
        own.translation() = parts[i].position_m - own.linear() * parts[i].position_m;
      }
      EXPECT_TRUE((motion[1] * own).isApprox(motion[i], 1e-5f)) << "leaf " << i << " t " << t;
    }
    // One part's chain gives the same motion as the whole scene's pass.
    for (const Part& p : parts) EXPECT_TRUE(sway.transformOf(p.id, t).isApprox(motion[p.id - 1], 1e-6f)) << p.id;
  }
}

// oneBranch with a second-level branch (a twig) on it, optionally a leaf on the twig, and a fruit
// on the twig last.
std::vector<Part> branchWithTwigAndFruit(int leaves, bool leaf_on_twig) {
  std::vector<Part> parts = oneBranch(2.0, 0.03, leaves);
  Part twig;
  twig.id = static_cast<PartId>(parts.size() + 1);
  twig.type = PartType::kBranch;
  twig.level = 2;
  twig.parent_id = 2;
  twig.position_m = Eigen::Vector3f(0, 1.4f, 1.5f);
  twig.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(-0.25f * static_cast<float>(kPi), Eigen::Vector3f::UnitX()));
  twig.size_m = Eigen::Vector3f(0.01f, 0.01f, 0.6f);
  parts.push_back(twig);
  if (leaf_on_twig) {
    Part leaf = parts[2];
    leaf.id = static_cast<PartId>(parts.size() + 1);
    leaf.parent_id = twig.id;
    leaf.position_m = Eigen::Vector3f(0, 1.6f, 1.7f);
    parts.push_back(leaf);
  }
  Part fruit;
  fruit.id = static_cast<PartId>(parts.size() + 1);
  fruit.type = PartType::kFruit;
  fruit.parent_id = twig.id;
  fruit.position_m = Eigen::Vector3f(0, 1.7f, 1.6f);
  fruit.size_m = Eigen::Vector3f(0.04f, 0.04f, 0.05f);
  parts.push_back(fruit);
  return parts;
}

WindParams gustyWind() {
  WindParams wind = windAcrossY(7.0, 0.4);
  wind.gusts.push_back(WindGust{5.0, 2.0, 6.0, 0.0, true});
  return wind;
}

// No point of any part moves farther than its bound, over many instants of a gusty, turbulent wind.
TEST(CanopySway, DisplacementsStayWithinTheirBounds) {
  const std::vector<Part> parts = branchWithTwigAndFruit(10, false);
  const Part& twig = parts[parts.size() - 2];
  const Part& fruit = parts.back();
  const CanopySway sway(parts, SwayParams(), gustyWind(), 4);
  ASSERT_NE(sway.mode(fruit.id), nullptr);
  EXPECT_TRUE(sway.mode(fruit.id)->pendulum);
  // Points of each part: its position and the far end along its axis (stems), or its box corners.
  std::vector<std::vector<Eigen::Vector3f>> points(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Part& p = parts[i];
    points[i].push_back(p.position_m);
    points[i].push_back(p.position_m + p.size_m.z() * (p.orientation * Eigen::Vector3f::UnitZ()));
    points[i].push_back(p.position_m + p.orientation * (0.5f * p.size_m));
  }
  Random rng(9);
  std::vector<Eigen::Isometry3f> motion;
  std::vector<float> largest(parts.size(), 0.0f);
  for (int k = 0; k < 2000; ++k) {
    sway.transformsAt(rng.uniform(0.0, 60.0), &motion);
    for (std::size_t i = 0; i < parts.size(); ++i)
      for (const Eigen::Vector3f& q : points[i]) largest[i] = std::max(largest[i], (motion[i] * q - q).norm());
  }
  for (std::size_t i = 1; i < parts.size(); ++i) {
    EXPECT_LE(largest[i], sway.maxDisplacementM(parts[i].id) + 1e-6f) << "part " << parts[i].id;
    EXPECT_GT(largest[i], 0.0f) << "part " << parts[i].id;
  }
  // The bound is not vacuous: within a factor of ten of what moves.
  EXPECT_LT(sway.maxDisplacementM(twig.id), 10.0f * largest[twig.id - 1]);
}

// What a renderer rebuilds on the GPU: each mode's composed motion from the one-pass
// modeTransformsAt, and each part as its carrier's motion times its flutter (rigOf), equal to
// the whole scene's pass part by part.
TEST(CanopySway, ARigOfCarriersAndFluttersRebuildsEveryPartsMotion) {
  const std::vector<Part> parts = branchWithTwigAndFruit(6, true);
  const Part& twig = parts[parts.size() - 3];
  const Part& leaf = parts[parts.size() - 2];
  const CanopySway sway(parts, SwayParams(), gustyWind(), 4);
  EXPECT_EQ(sway.rigOf(1).carrier_mode, -1);  // the trunk
  EXPECT_FALSE(sway.rigOf(1).flutters);
  EXPECT_EQ(sway.rigOf(leaf.id).carrier_mode, sway.rigOf(twig.id).carrier_mode);
  EXPECT_TRUE(sway.rigOf(leaf.id).flutters);
  std::vector<Eigen::Isometry3f> motion, by_mode;
  for (const double t : {0.0, 3.1, 5.9, 47.25}) {
    sway.transformsAt(t, &motion);
    sway.modeTransformsAt(t, &by_mode);
    ASSERT_EQ(by_mode.size(), sway.modes().size());
    for (std::size_t j = 0; j < by_mode.size(); ++j)
      EXPECT_TRUE(by_mode[j].isApprox(motion[sway.modes()[j].part_id - 1], 1e-6f)) << "mode " << j << " t " << t;
    for (const Part& p : parts) {
      const CanopySway::PartRig rig = sway.rigOf(p.id);
      Eigen::Isometry3f rebuilt = rig.carrier_mode >= 0 ? by_mode[rig.carrier_mode] : Eigen::Isometry3f::Identity();
      if (rig.flutters) {
        const float angle = rig.flutter_amplitude_rad * std::sin(rig.flutter_omega_radps * static_cast<float>(t) +
                                                                 rig.flutter_phase_rad);
        Eigen::Isometry3f flutter = Eigen::Isometry3f::Identity();
        flutter.linear() = Eigen::AngleAxisf(angle, rig.flutter_axis).toRotationMatrix();
        flutter.translation() = rig.flutter_base_m - flutter.linear() * rig.flutter_base_m;
        rebuilt = rebuilt * flutter;
      }
      // Points a part's size away from its position agree to 10 um: float phases at t < 50 s.
      const Eigen::Vector3f q = p.position_m + p.orientation * (0.5f * p.size_m);
      EXPECT_LT((rebuilt * q - motion[p.id - 1] * q).norm(), 1e-5f) << "part " << p.id << " t " << t;
    }
  }
  EXPECT_THROW(sway.rigOf(static_cast<PartId>(parts.size() + 1)), std::invalid_argument);
}

TEST(CanopySway, OneSeedOneMotionAndStillAirIsStill) {
  const std::vector<Part> parts = oneBranch(1.5, 0.015, 5);
  std::vector<Eigen::Isometry3f> a, b, c;
  CanopySway(parts, SwayParams(), windAcrossY(5.0, 0.3), 11).transformsAt(4.2, &a);
  CanopySway(parts, SwayParams(), windAcrossY(5.0, 0.3), 11).transformsAt(4.2, &b);
  CanopySway(parts, SwayParams(), windAcrossY(5.0, 0.3), 12).transformsAt(4.2, &c);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(a[i].matrix(), b[i].matrix()) << i;
  }
  EXPECT_NE(a[1].matrix(), c[1].matrix());
  const CanopySway still(parts, SwayParams(), WindParams(), 11);
  EXPECT_FALSE(still.moving());
  still.transformsAt(4.2, &a);
  for (const Eigen::Isometry3f& m : a) EXPECT_EQ(m.matrix(), Eigen::Isometry3f::Identity().matrix());
  EXPECT_EQ(still.maxDisplacementM(2), 0.0f);
}

TEST(SwayParams, BadValuesAreNamed) {
  EXPECT_EQ(SwayParams().validate(), "");
  SwayParams p;
  p.damping_ratio = 1.5;
  EXPECT_NE(p.validate().find("damping_ratio"), std::string::npos);
  p = SwayParams();
  p.youngs_modulus_pa = std::nan("");
  EXPECT_NE(p.validate().find("youngs_modulus_pa"), std::string::npos);
  p = SwayParams();
  p.max_frequency_hz = 0.01;
  EXPECT_NE(p.validate().find("max_frequency_hz"), std::string::npos);
  std::vector<Part> parts = oneBranch(1.0, 0.01, 0);
  parts[1].parent_id = 9;
  EXPECT_THROW(CanopySway(parts, SwayParams(), windAcrossY(3.0, 0.2), 1), std::invalid_argument);
}

}  // namespace
}  // namespace agri_fly

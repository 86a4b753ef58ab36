// The DEM as the coupled gas solver drives it (bridge/dem_bridge.hpp) is the run of `slagdem run`:
// the same time-step guard, the same one-writer rule for its run folder, the same outputs.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "slagdem/bridge/dem_bridge.hpp"

namespace fs = std::filesystem;
using slagdem::bridge::DemRun;

namespace {

const std::string kCase = "../cases/coupled/nsp-nsw/slice/dem.yaml";

// Hertz impact of one particle (R = 1e-4 m, 1100 kg/m^3, Y = 3 GPa, nu = 0.37, the case's) on a
// flat wall of the same material at 1 m/s: t_c = 2.87 (m^2 / (R Y*^2 v))^(1/5), Y* = Y / (2 (1 - nu^2))
double hertz_wall_contact_time() {
  const double r = 1e-4, rho = 1100.0, y = 3.0e9, nu = 0.37;
  const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  const double ys = y / (2.0 * (1.0 - nu * nu));
  return 2.87 * std::pow(m * m / (r * ys * ys), 0.2);
}

std::string dt_set(double dt) {
  char b[64];
  std::snprintf(b, sizeof b, "time.dt=%.6g", dt);
  return b;
}

fs::path temp_folder(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("slagdem-bridge-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

}  // namespace

// A time step that resolves the wall contact in 5 steps is refused as by `slagdem run` (a physical
// fault, before anything is written); one that resolves it in 20 steps is accepted.
TEST(Bridge, ChecksTheTimeStepAsSlagdemRunDoes) {
  const double tc = hertz_wall_contact_time();
  ASSERT_GT(tc, 1e-6);  // (1.69e-6 s)
  ASSERT_LT(tc, 2e-6);
  try {
    (void)DemRun::open(kCase, {dt_set(tc / 5.0)});
    FAIL() << "a time step of t_c / 5 was accepted";
  } catch (const slagdem::bridge::PhysicalFault& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("time step too large for the contact time"), std::string::npos) << m;
    EXPECT_NE(m.find("time.dt"), std::string::npos) << m;
  }
  EXPECT_NO_THROW((void)DemRun::open(kCase, {dt_set(tc / 20.0)}));
}

// While one run writes its folder, a second one cannot take it (not even with force), and the
// folder the first one finishes is a complete run folder.
TEST(Bridge, OneWriterPerRunFolder) {
  const fs::path dir = temp_folder("lock");
  auto a = DemRun::open(kCase, {"particles.count=50"});
  a->create_run_folder(dir.string(), false);
  auto b = DemRun::open(kCase, {"particles.count=50"});
  try {
    b->create_run_folder(dir.string(), true);
    FAIL() << "a second writer took the run folder";
  } catch (const slagdem::bridge::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("being written by another slagdem process"), std::string::npos) << e.what();
  }
  a->advance(200);
  a->finish();
  for (const char* f : {"case.resolved.yaml", "energy.csv", "final_state.csv", "summary.json", "wall_impacts.csv"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  std::ifstream e(dir / "energy.csv");
  std::string line;
  int rows = -1;
  while (std::getline(e, line)) ++rows;
  EXPECT_EQ(rows, 1 + 1) << "energy rows at steps 0 and 200 (energy_every 1000, the last step's row)";
  a.reset();
  fs::remove_all(dir);
}

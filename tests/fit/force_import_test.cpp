#include "fit/force_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/error.h"

namespace panto::fit {
namespace {
namespace fs = std::filesystem;

// The v1912 files come from a real run (tests/data/openfoam/v1912/README.md: a 2D square
// cylinder, 0 → 1 s, restarted from 0.5 s to 1.5 s, Δt = 0.05 s); the v2206 and OpenFOAM.org
// files hold the first ten rows of that run in the newer layouts, the Fluent files are
// hand-written (tests/data/openfoam/README.md, tests/data/fluent/README.md). Expected numbers
// are the files' digits: from_chars and the compiler both round a decimal string to the
// nearest double, so they compare exactly.
const fs::path kData = fs::path(PANTO_SOURCE_DIR) / "tests" / "data";
const fs::path kV1912 = kData / "openfoam" / "v1912" / "postProcessing";

fs::path scratch(const std::string& test) {
  const fs::path d = fs::temp_directory_path() / ("panto_force_import_" + test);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kV1912ForceHeader =
    "# Force         \n# CofR          : (0.00000000e+00 0.00000000e+00 0.00000000e+00)\n#\n"
    "# Time          \t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n";

TEST(ForceImport, OpenFoamV1912ForceAndMomentToTheFilesDigits) {
  const ForceTable t = read_openfoam(kV1912 / "forces" / "0");
  EXPECT_EQ(t.format, "OpenFOAM forces, force.dat (openfoam.com v1706-v2112) + moment.dat (openfoam.com v1706-v2112)");
  ASSERT_EQ(t.rows(), 20u);
  ASSERT_EQ(t.files.size(), 2u);
  EXPECT_EQ(t.files[0], kV1912 / "forces" / "0" / "force.dat");
  EXPECT_EQ(t.meta("CofR"), "(0.00000000e+00 0.00000000e+00 0.00000000e+00)");
  ASSERT_EQ(t.channels.size(), 18u);
  EXPECT_EQ(t.channels[0].name, "force_total_x");
  EXPECT_EQ(t.channels[8].name, "force_viscous_z");
  EXPECT_EQ(t.channels[9].name, "moment_total_x");
  EXPECT_EQ(t.unit("force_pressure_y"), "N");
  EXPECT_EQ(t.unit("moment_total_z"), "N*m");
  // force.dat line 5: 0.05  (2.92672355e+01 -1.79982450e-04 0.00000000e+00)  (2.88987031e+01 ...
  EXPECT_EQ(t.time_s[0], 0.05);
  EXPECT_EQ(t.column("force_total_x")[0], 2.92672355e+01);
  EXPECT_EQ(t.column("force_total_y")[0], -1.79982450e-04);
  EXPECT_EQ(t.column("force_pressure_x")[0], 2.88987031e+01);
  EXPECT_EQ(t.column("force_viscous_y")[0], -3.84740645e-07);
  // moment.dat line 6: 0.1  (-1.17258658e-04 1.17977978e+00 4.16459631e-05) ... (... -3.50428363e-07)
  EXPECT_EQ(t.column("moment_total_x")[1], -1.17258658e-04);
  EXPECT_EQ(t.column("moment_viscous_z")[1], -3.50428363e-07);
  // line 24, the last: t = 1
  EXPECT_EQ(t.time_s[19], 1.0);
  EXPECT_EQ(t.column("force_total_y")[19], -4.81562802e-07);
  EXPECT_EQ(t.where(0), (kV1912 / "forces" / "0" / "force.dat").string() + ":5");
  // One file alone reads the same rows.
  const ForceTable f = read_openfoam(kV1912 / "forces" / "0" / "force.dat");
  EXPECT_EQ(f.channels.size(), 9u);
  EXPECT_EQ(f.column("force_total_y"), t.column("force_total_y"));
}

TEST(ForceImport, RestartsMergeWithTheLaterDirectoryWinning) {
  const ForceTable t = read_openfoam(kV1912 / "forces");
  // 0/ holds 0.05 … 1 (20 rows), 0.5/ holds 0.55 … 1.5 (20 rows): 10 + 20 rows.
  ASSERT_EQ(t.rows(), 30u);
  ASSERT_EQ(t.files.size(), 4u);
  EXPECT_EQ(t.files[2], kV1912 / "forces" / "0.5" / "force.dat");
  for (std::size_t i = 0; i < t.rows(); ++i) EXPECT_NEAR(t.time_s[i], 0.05 * double(i + 1), 1e-12) << i;
  // 0.5: the last row of the first run; 0.55: the restart's first row (0.5/force.dat line 5,
  // total_y 2.71016369e-05), not the first run's (0/force.dat line 15: 2.70751093e-05).
  EXPECT_EQ(t.where(9), (kV1912 / "forces" / "0" / "force.dat").string() + ":14");
  EXPECT_EQ(t.where(10), (kV1912 / "forces" / "0.5" / "force.dat").string() + ":5");
  EXPECT_EQ(t.column("force_total_y")[10], 2.71016369e-05);
  EXPECT_EQ(t.column("moment_total_z")[10], read_openfoam(kV1912 / "forces" / "0.5").column("moment_total_z")[0]);
  // 1: from the restart (0.5/force.dat line 14), where the first run had -4.81562802e-07.
  EXPECT_EQ(t.column("force_total_y")[19], -4.90282587e-07);
  EXPECT_EQ(t.column("force_total_x")[29], 1.35937285e+00);

  // A second run from the same start time finds force.dat there and writes force_<time>.dat
  // (openfoam.com writeFile::newFileAtTime): the later run, read after force.dat.
  const fs::path d = scratch("again");
  write(d / "0.5" / "force.dat", kV1912ForceHeader + "0.55\t(1 2 3)\t(1 2 3)\t(0 0 0)\n0.6\t(1 2 3)\t(1 2 3)\t(0 0 0)\n");
  write(d / "0.5" / "force_0.5.dat", kV1912ForceHeader + "0.55\t(4 5 6)\t(4 5 6)\t(0 0 0)\n");
  const ForceTable again = read_openfoam(d);
  EXPECT_EQ(again.time_s, (std::vector<double>{0.55}));
  EXPECT_EQ(again.column("force_total_x"), (std::vector<double>{4}));
  EXPECT_EQ(again.where(0), (d / "0.5" / "force_0.5.dat").string() + ":5");
}

TEST(ForceImport, CoefficientsAndTheForcesTheyStandFor) {
  const ForceTable c = read_openfoam(kV1912 / "forceCoeffs");
  EXPECT_EQ(c.format, "OpenFOAM forceCoeffs, coefficient.dat (openfoam.com)");
  ASSERT_EQ(c.rows(), 30u);
  const std::vector<std::string> names = {"Cd",    "Cs",    "Cl",    "CmRoll", "CmPitch", "CmYaw",
                                          "Cd(f)", "Cd(r)", "Cs(f)", "Cs(r)",  "Cl(f)",   "Cl(r)"};
  ASSERT_EQ(c.channels.size(), names.size());
  for (std::size_t j = 0; j < names.size(); ++j) {
    EXPECT_EQ(c.channels[j].name, names[j]);
    EXPECT_EQ(c.channels[j].unit, "1");
  }
  // coefficient.dat line 16: 0.05  4.87787259e+01  0  -2.99970750e-04  1.49985375e-04 ...
  EXPECT_EQ(c.column("Cd")[0], 4.87787259e+01);
  EXPECT_EQ(c.column("Cl")[0], -2.99970750e-04);
  EXPECT_EQ(c.column("Cl(r)")[0], -1.96100890e-04);
  EXPECT_EQ(c.meta("magUInf"), "1.00000000e+00");
  EXPECT_EQ(c.meta("liftDir"), "(0.00000000e+00 1.00000000e+00 0.00000000e+00)");
  // The case's rhoInf = 1.2 kg/m³, magUInf = 1 m/s, Aref = 1 m²: ½ρU²A = 0.6 N.
  const double qA = reference_force_N(c, 1.2);
  EXPECT_DOUBLE_EQ(qA, 0.6);
  const ForceTable f = forces_from_coefficients(c, qA, std::stod(c.meta("lRef")));
  EXPECT_EQ(f.unit("Fd"), "N");
  EXPECT_EQ(f.unit("Fl(f)"), "N");
  EXPECT_EQ(f.unit("MPitch"), "N*m");
  EXPECT_EQ(f.column("Fd")[0], 4.87787259e+01 * qA);
  // Against the forces function object of the same run (dragDir x, liftDir y): both files
  // print 9 significant digits, so each side carries up to 5e-9 relative rounding.
  const ForceTable forces = read_openfoam(kV1912 / "forces");
  for (std::size_t i = 0; i < c.rows(); ++i) {
    ASSERT_EQ(f.time_s[i], forces.time_s[i]);
    const double fx = forces.column("force_total_x")[i], fy = forces.column("force_total_y")[i];
    EXPECT_NEAR(f.column("Fd")[i], fx, 1e-8 * std::abs(fx)) << i;
    EXPECT_NEAR(f.column("Fl")[i], fy, 1e-8 * std::abs(fy)) << i;
  }
  EXPECT_EQ(error_of([&] { reference_force_N(read_openfoam(kV1912 / "forces"), 1.2); }),
            (kV1912 / "forces" / "0" / "force.dat").string() + ", " + (kV1912 / "forces" / "0" / "moment.dat").string() +
                ", " + (kV1912 / "forces" / "0.5" / "force.dat").string() + ", " +
                (kV1912 / "forces" / "0.5" / "moment.dat").string() +
                ": no header value 'magUInf': expected one (as OpenFOAM's forceCoeffs writes)");
}

TEST(ForceImport, NewerOpenFoamLayoutsReadToTheSameNumbers) {
  const ForceTable v1912 = read_openfoam(kV1912 / "forces" / "0");
  const ForceTable com = read_openfoam(kData / "openfoam" / "v2206" / "postProcessing" / "forces");
  EXPECT_EQ(com.format, "OpenFOAM forces, force.dat (openfoam.com v2206+)");
  ASSERT_EQ(com.rows(), 10u);
  ASSERT_EQ(com.channels.size(), 9u);
  for (std::size_t j = 0; j < com.channels.size(); ++j) {
    EXPECT_EQ(com.channels[j].name, v1912.channels[j].name);
    const auto& a = com.columns[j];
    EXPECT_EQ(a, std::vector<double>(v1912.columns[j].begin(), v1912.columns[j].begin() + 10)) << com.channels[j].name;
  }
  // OpenFOAM.org's forces.dat has the pressure and viscous parts only; the total is their sum.
  const ForceTable org = read_openfoam(kData / "openfoam" / "org11" / "postProcessing" / "forces");
  EXPECT_EQ(org.format, "OpenFOAM forces, forces.dat (OpenFOAM.org; openfoam.com before v1706)");
  ASSERT_EQ(org.rows(), 10u);
  const std::vector<std::string> names = {"force_total_x",     "force_total_y",     "force_total_z",
                                          "force_pressure_x",  "force_pressure_y",  "force_pressure_z",
                                          "force_viscous_x",   "force_viscous_y",   "force_viscous_z",
                                          "moment_total_x",    "moment_total_y",    "moment_total_z",
                                          "moment_pressure_x", "moment_pressure_y", "moment_pressure_z",
                                          "moment_viscous_x",  "moment_viscous_y",  "moment_viscous_z"};
  ASSERT_EQ(org.channels.size(), names.size());
  for (std::size_t j = 0; j < names.size(); ++j) EXPECT_EQ(org.channels[j].name, names[j]);
  for (const char* part : {"force_pressure_", "force_viscous_", "moment_pressure_", "moment_viscous_"})
    for (const char* c : {"x", "y", "z"}) {
      const std::string n = std::string(part) + c;
      EXPECT_EQ(org.column(n), std::vector<double>(v1912.column(n).begin(), v1912.column(n).begin() + 10)) << n;
    }
  EXPECT_EQ(org.column("force_total_x")[0], 2.88987031e+01 + 3.68532425e-01);
  for (std::size_t i = 0; i < org.rows(); ++i)  // v1912 printed the unrounded sum: 5e-9 relative each
    EXPECT_NEAR(org.column("force_total_x")[i], v1912.column("force_total_x")[i],
                1e-8 * std::abs(v1912.column("force_total_x")[i])) << i;

  // openfoam.com before v1706 and OpenFOAM.org before 11 always wrote the porous part.
  const fs::path d = scratch("org_porous");
  write(d / "forces.dat",
        "# Forces\n# CofR          : (0 0 0)\n"
        "# Time          forces(pressure viscous porous)\tmoments(pressure viscous porous)\n"
        "0.1\t((1 2 3) (0.5 0.25 0.125) (4 0 0)) ((1 0 0) (0 1 0) (0 0 1))\n");
  const ForceTable porous = read_openfoam(d / "forces.dat");
  ASSERT_EQ(porous.channels.size(), 24u);
  EXPECT_EQ(porous.column("force_total_x"), (std::vector<double>{5.5}));
  EXPECT_EQ(porous.column("force_porous_x"), (std::vector<double>{4}));
  EXPECT_EQ(porous.column("moment_total_z"), (std::vector<double>{1}));

  const ForceTable v1912c = read_openfoam(kV1912 / "forceCoeffs" / "0");
  const ForceTable comc = read_openfoam(kData / "openfoam" / "v2206" / "postProcessing" / "forceCoeffs");
  ASSERT_EQ(comc.channels.size(), 3u);
  for (const char* n : {"Cd", "Cl", "CmPitch"})
    EXPECT_EQ(comc.column(n), std::vector<double>(v1912c.column(n).begin(), v1912c.column(n).begin() + 10)) << n;
  EXPECT_EQ(comc.meta("Aref"), "1.00000000e+00");
  const ForceTable orgc = read_openfoam(kData / "openfoam" / "org11" / "postProcessing" / "forceCoeffs");
  EXPECT_EQ(orgc.format, "OpenFOAM forceCoeffs, forceCoeffs.dat (OpenFOAM.org)");
  ASSERT_EQ(orgc.channels.size(), 5u);
  EXPECT_EQ(orgc.channels[0].name, "Cm");
  EXPECT_EQ(orgc.channels[4].name, "Cl(r)");
  EXPECT_EQ(orgc.column("Cd")[0], 4.87787258e+01);  // Fx/0.6 of the printed v1912 force, rounded again
  EXPECT_EQ(orgc.meta("pitchAxis"), "(0.00000000e+00 0.00000000e+00 1.00000000e+00)");
  const ForceTable orgf = forces_from_coefficients(orgc, reference_force_N(orgc, 1.2), 1.0);
  EXPECT_EQ(orgf.unit("M"), "N*m");
  for (std::size_t i = 0; i < orgc.rows(); ++i)  // two roundings of 9 digits, 5e-9 relative each
    EXPECT_NEAR(orgc.column("Cd")[i], v1912c.column("Cd")[i], 1e-8 * v1912c.column("Cd")[i]) << i;
}

TEST(ForceImport, FluentReportFiles) {
  const fs::path lift = kData / "fluent" / "lift-rfile.out";
  const ForceTable t = read_fluent_report(lift, {.units = {{"lift-rep", "N"}}});
  EXPECT_EQ(t.format, "Fluent report file");
  EXPECT_EQ(t.meta("title"), "lift-rfile");
  ASSERT_EQ(t.rows(), 6u);
  ASSERT_EQ(t.channels.size(), 2u);  // "Time Step" is an index, "flow-time" the time
  EXPECT_EQ(t.channels[0].name, "lift-rep");
  EXPECT_EQ(t.channels[0].unit, "N");
  EXPECT_EQ(t.channels[1].unit, "");  // not stated in the file, not given
  EXPECT_EQ(t.time_s[0], 8e-06);
  EXPECT_EQ(t.time_s[5], 4.8e-05);
  EXPECT_EQ(t.column("lift-rep")[2], -4.146311);
  EXPECT_EQ(t.column("drag-rep")[5], 35.10259);
  EXPECT_EQ(t.where(0), lift.string() + ":4");
  EXPECT_EQ(read_force_history(lift).column("lift-rep"), t.column("lift-rep"));

  // Reported every iteration: the last row of each flow-time, the converged iteration, stays.
  const fs::path iter = kData / "fluent" / "panhead-iter-rfile.out";
  const ForceTable it = read_fluent_report(iter);
  EXPECT_EQ(it.time_s, (std::vector<double>{0.0001, 0.0002, 0.0003, 0.0004}));
  EXPECT_EQ(it.column("lift-rep"), (std::vector<double>{12.25, 12.0625, 11.75, 11.875}));
  EXPECT_EQ(it.unit("delta-time"), "s");
  EXPECT_EQ(it.where(0), iter.string() + ":5");

  // "Time Step" without "flow-time": the time from a given step.
  const fs::path d = scratch("fluent");
  write(d / "steps.out", "\"cl-rfile\"\n(\"Time Step\" \"cl-rep\")\n1 0.5\n2 0.75\n");
  const ForceTable s = read_fluent_report(d / "steps.out", {.units = {}, .time_step_s = 8e-6});
  EXPECT_EQ(s.time_s, (std::vector<double>{8e-6, 16e-6}));
  EXPECT_EQ(error_of([&] { read_fluent_report(d / "steps.out"); }),
            (d / "steps.out").string() +
                ":2: columns (Time Step cl-rep): expected \"flow-time\" (or \"Time Step\" with "
                "FluentReportOptions::time_step_s); a steady report has no time");
  // A restart appended to the file repeats the column line; the later rows win.
  write(d / "restart.out",
        "\"l\"\n(\"Time Step\" \"l-rep\" \"flow-time\")\n1 1 0.1\n2 2 0.2\n3 3 0.3\n"
        "(\"Time Step\" \"l-rep\" \"flow-time\")\n2 20 0.2\n3 30 0.3\n4 40 0.4\n");
  const ForceTable r = read_fluent_report(d / "restart.out");
  EXPECT_EQ(r.time_s, (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(r.column("l-rep"), (std::vector<double>{1, 20, 30, 40}));
  EXPECT_EQ(r.where(1), (d / "restart.out").string() + ":7");
}

TEST(ForceImport, CsvWithUnitsInTheHeader) {
  const fs::path d = scratch("csv");
  write(d / "run.csv",
        "# source: a hand-made table\n"
        "time [s], lift [N], Fy_N_per_m, y (m), v_mps, Cl(f)\n"
        "0, 1.5, 2, 0.01, -0.5, 0.25\n"
        "0.5, 2.5, 3, 0.02, 0.5, 0.5\n");
  const ForceTable t = read_force_history(d / "run.csv");
  EXPECT_EQ(t.format, "CSV");
  EXPECT_EQ(t.meta("source"), "a hand-made table");
  EXPECT_EQ(t.time_s, (std::vector<double>{0, 0.5}));
  ASSERT_EQ(t.channels.size(), 5u);
  const std::vector<Channel> expected = {{"lift", "N"}, {"Fy_N_per_m", "N/m"}, {"y", "m"}, {"v_mps", "m/s"}, {"Cl(f)", ""}};
  for (std::size_t j = 0; j < expected.size(); ++j) {
    EXPECT_EQ(t.channels[j].name, expected[j].name);
    EXPECT_EQ(t.channels[j].unit, expected[j].unit);
  }
  EXPECT_EQ(t.column("lift"), (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(t.where(1), (d / "run.csv").string() + ":4");
  write(d / "ms.csv", "time_ms,lift_N\n0,1\n8,2\n");
  EXPECT_EQ(read_force_csv(d / "ms.csv").time_s, (std::vector<double>{0, 0.008}));
}

// Motion y = 0.02 − 0.004 t m on its own time grid (0, 0.07, …), paired with the v1912 force
// times (0.05, 0.1, …): linear interpolation of a linear function is exact up to rounding,
// a few ulps of 0.02 (3.5e-18 each).
TEST(ForceImport, MotionIsPairedByTimeAndNeverExtrapolatedBeyondTheTolerance) {
  const fs::path d = scratch("motion");
  auto motion_csv = [&](const std::string& name, int steps) {
    std::string s = "time_s,y_m,v_mps\n";
    for (int k = 0; k <= steps; ++k) {
      const double t = 0.07 * k;
      char row[96];
      std::snprintf(row, sizeof row, "%.17g,%.17g,-0.004\n", t, 0.02 - 0.004 * t);
      s += row;
    }
    write(d / name, s);
    return d / name;
  };
  const ForceTable forces = read_openfoam(kV1912 / "forces");
  const fs::path long_motion = motion_csv("long.csv", 22);  // 0 … 1.54 s
  const ForceTable p = pair_motion(forces, read_force_csv(long_motion));
  ASSERT_EQ(p.rows(), forces.rows());
  EXPECT_EQ(p.unit("y_m"), "m");
  EXPECT_EQ(p.files.back(), long_motion);
  for (std::size_t i = 0; i < p.rows(); ++i) {
    EXPECT_NEAR(p.column("y_m")[i], 0.02 - 0.004 * p.time_s[i], 1e-17) << i;
    EXPECT_EQ(p.column("v_mps")[i], -0.004);
    EXPECT_EQ(p.column("force_total_x")[i], forces.column("force_total_x")[i]);
  }
  // Motion to 1.47 s: the forces at 1.5 s lie 0.03 s beyond it.
  const fs::path short_motion = motion_csv("short.csv", 21);
  const ForceTable m = read_force_csv(short_motion);
  EXPECT_EQ(error_of([&] { pair_motion(forces, m, 0.02); }),
            (kV1912 / "forces" / "0.5" / "force.dat").string() +
                ":24: time = 1.5: outside the motion's times [0, 1.47] s of " + short_motion.string() +
                " by more than the tolerance 0.02 s: expected forces within the motion (crop them with between)");
  const ForceTable within = pair_motion(forces, m, 0.04);  // the end segment extended: still exact
  EXPECT_NEAR(within.column("y_m").back(), 0.02 - 0.004 * 1.5, 1e-17);
  EXPECT_EQ(pair_motion(between(forces, 0, 1.47), m).rows(), 29u);
  const ForceTable clash = read_force_csv(long_motion);
  EXPECT_EQ(error_of([&] { pair_motion(p, clash, 0.0, {"y_m"}); }),
            long_motion.string() + ": motion column 'y_m': also a column of " + (kV1912 / "forces" / "0" / "force.dat").string() +
                ", " + (kV1912 / "forces" / "0" / "moment.dat").string() + ", " +
                (kV1912 / "forces" / "0.5" / "force.dat").string() + ", " +
                (kV1912 / "forces" / "0.5" / "moment.dat").string() + ", " + long_motion.string() +
                ": expected distinct names");
}

TEST(ForceImport, BadFilesNameTheFileAndTheLine) {
  const fs::path d = scratch("bad");
  write(d / "notes.txt", "\nhello\n");
  EXPECT_EQ(error_of([&] { read_force_history(d / "notes.txt"); }),
            (d / "notes.txt").string() +
                ":2: 'hello': unknown format: expected an OpenFOAM postProcessing directory or .dat file, a Fluent "
                "report file (a quoted title line) or a .csv with a header row");

  write(d / "cell" / "0" / "force.dat",
        kV1912ForceHeader + "0.05\t(1 2 3)\t(1 2 3)\t(0 0 0)\n0.1\t(1 abc 3)\t(1 2 3)\t(0 0 0)\n");
  EXPECT_EQ(error_of([&] { read_openfoam(d / "cell"); }),
            (d / "cell" / "0" / "force.dat").string() + ":6: column 'force_total_y' = 'abc': expected a finite number");

  write(d / "short" / "force.dat", kV1912ForceHeader + "0.05\t(1 2 3)\t(1 2 3)\t(0 0)\n");
  EXPECT_EQ(error_of([&] { read_openfoam(d / "short" / "force.dat"); }),
            (d / "short" / "force.dat").string() +
                ":5: 8 values after the time: expected 9 (the columns of the header at line 4)");

  // A restart whose own times go back: after the merge the time must still increase.
  write(d / "restart" / "0" / "force.dat", kV1912ForceHeader + "0.05\t(1 2 3)\t(1 2 3)\t(0 0 0)\n");
  write(d / "restart" / "0.5" / "force.dat",
        kV1912ForceHeader + "0.55\t(1 2 3)\t(1 2 3)\t(0 0 0)\n0.6\t(1 2 3)\t(1 2 3)\t(0 0 0)\n"
                            "0.58\t(1 2 3)\t(1 2 3)\t(0 0 0)\n");
  EXPECT_EQ(error_of([&] { read_openfoam(d / "restart"); }),
            (d / "restart" / "0.5" / "force.dat").string() + ":7: time = 0.58: expected more than 0.6 (the time at " +
                (d / "restart" / "0.5" / "force.dat").string() + ":6)");

  // Restarts with other columns (porosity switched on in the second).
  write(d / "columns" / "0" / "force.dat", kV1912ForceHeader + "0.05\t(1 2 3)\t(1 2 3)\t(0 0 0)\n");
  write(d / "columns" / "0.5" / "force.dat",
        "# Force\n# Time\t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t"
        "(viscous_x viscous_y viscous_z)\t(porous_x porous_y porous_z)\n0.55\t(1 2 3)\t(1 2 3)\t(0 0 0)\t(0 0 0)\n");
  EXPECT_EQ(error_of([&] { read_openfoam(d / "columns"); }),
            (d / "columns" / "0.5" / "force.dat").string() +
                ": columns force_porous_x [N], force_porous_y [N], force_porous_z [N] only here: expected the same "
                "columns in the restarts of one run");

  write(d / "empty" / "0" / "p.dat", "# p\n");
  EXPECT_EQ(error_of([&] { read_openfoam(d / "empty"); }),
            (d / "empty").string() +
                ": no force.dat, moment.dat, forces.dat, coefficient.dat or forceCoeffs.dat in its start-time directories "
                "0: expected the output of a forces or forceCoeffs function object");

  write(d / "noheader.dat", "0.05 1 2 3\n");
  EXPECT_EQ(error_of([&] { read_openfoam(d / "noheader.dat"); }),
            (d / "noheader.dat").string() +
                ":1: no '# Time ...' header line: expected an OpenFOAM forces or forceCoeffs .dat file (force.dat, "
                "moment.dat, forces.dat, coefficient.dat, forceCoeffs.dat)");

  write(d / "steady.out", "\"cd-rfile\"\n(\"Iteration\" \"cd-1\")\n1 0.9\n");
  EXPECT_EQ(error_of([&] { read_force_history(d / "steady.out"); }),
            (d / "steady.out").string() +
                ":2: columns (Iteration cd-1): expected \"flow-time\" (or \"Time Step\" with "
                "FluentReportOptions::time_step_s); a steady report has no time");
  write(d / "ragged.out", "\"l\"\n(\"Time Step\" \"l-rep\" \"flow-time\")\n1 1 0.1\n2 0.2\n");
  EXPECT_EQ(error_of([&] { read_fluent_report(d / "ragged.out"); }),
            (d / "ragged.out").string() + ":4: 2 values: expected 3 (the columns at line 2)");
  write(d / "nan.out", "\"l\"\n(\"Time Step\" \"l-rep\" \"flow-time\")\n1 nan 0.1\n");
  EXPECT_EQ(error_of([&] { read_fluent_report(d / "nan.out"); }),
            (d / "nan.out").string() + ":3: column 'l-rep' = 'nan': expected a finite number");

  write(d / "notime.csv", "lift_N,y_m\n1,2\n");
  EXPECT_EQ(error_of([&] { read_force_csv(d / "notime.csv"); }),
            (d / "notime.csv").string() + ":1: columns lift_N, y_m: expected a time column (time_s, 'time [s]', 'time (s)')");
  write(d / "back.csv", "# a comment\ntime_s,lift_N\n0,1\n\n0.5,2\n0.25,3\n");
  EXPECT_EQ(error_of([&] { read_force_csv(d / "back.csv"); }),
            (d / "back.csv").string() + ":6: time = 0.25: expected more than 0.5 (the time at " +
                (d / "back.csv").string() + ":5)");
}

TEST(ForceImport, RoundTripIntoATrainingSetAtItsSampleTime) {
  const fs::path d = scratch("training");
  std::string s = "time_s,y_m\n";
  for (int k = 0; k <= 16; ++k) s += std::to_string(0.1 * k) + "," + std::to_string(0.02 - 0.004 * 0.1 * k) + "\n";
  write(d / "motion.csv", s);
  // The 2D case is 1 m deep: its forces in N are N/m of span.
  const ForceTable paired = per_span(pair_motion(read_openfoam(kV1912 / "forces"), read_force_csv(d / "motion.csv")), 1.0);
  EXPECT_EQ(paired.unit("force_total_y"), "N/m");
  EXPECT_EQ(paired.unit("moment_total_z"), "N*m/m");
  EXPECT_EQ(paired.unit("y_m"), "m");

  // At the run's own step nothing is filtered: the run holds the table's numbers.
  TrainingSet at_step(0.05, {{"strip_heave", "m"}}, {{"strip_lift", "N/m"}});
  at_step.add_run(to_training_run(paired, at_step, {"y_m"}, {"force_total_y"}, "v1912"));
  const TrainingRun& r = at_step.runs().front();
  ASSERT_EQ(r.samples(), 30);
  for (Eigen::Index k = 0; k < r.samples(); ++k) {
    EXPECT_EQ(r.y(k, 0), paired.column("force_total_y")[std::size_t(k)]);
    EXPECT_EQ(r.u(k, 0), paired.column("y_m")[std::size_t(k)]);
  }

  // At Ts = 0.1 s = 2 steps: what fit::decimate makes of the same columns.
  TrainingSet set(0.1, {{"strip_heave", "m"}}, {{"strip_lift", "N/m"}});
  set.add_run(to_training_run(paired, set, {"y_m"}, {"force_total_y"}, "v1912", "hash"));
  TrainingRun raw{"v1912", "hash", Eigen::MatrixXd(30, 1), Eigen::MatrixXd(30, 1)};
  for (int k = 0; k < 30; ++k) {
    raw.u(k, 0) = paired.column("y_m")[std::size_t(k)];
    raw.y(k, 0) = paired.column("force_total_y")[std::size_t(k)];
  }
  const TrainingRun expected = decimate(raw, 0.05, 0.1);
  ASSERT_EQ(set.runs().front().samples(), 15);
  EXPECT_EQ(set.runs().front().u, expected.u);
  EXPECT_EQ(set.runs().front().y, expected.y);
  const ForceTable r01 = resample(paired, 0.1);
  ASSERT_EQ(r01.rows(), 15u);
  EXPECT_NEAR(r01.time_s.back(), 1.45, 1e-15);

  // Forces in N for an output in N/m: refused, naming the way to convert them.
  const ForceTable in_N = pair_motion(read_openfoam(kV1912 / "forces" / "0" / "force.dat"), read_force_csv(d / "motion.csv"));
  EXPECT_EQ(error_of([&] { to_training_run(in_N, set, {"y_m"}, {"force_total_y"}, "raw"); }),
            (kV1912 / "forces" / "0" / "force.dat").string() + ", " + (d / "motion.csv").string() +
                ": column 'force_total_y' in N: expected N/m for the training output 'strip_lift' (per_span turns a 2D "
                "case's N into N/m; Fluent units come with FluentReportOptions::units)");
  const std::string unit_error = error_of([&] {
    to_training_run(read_openfoam(kV1912 / "forces" / "0" / "force.dat"), set, {"force_total_x"}, {"force_total_y"}, "raw");
  });
  EXPECT_EQ(unit_error, (kV1912 / "forces" / "0" / "force.dat").string() +
                            ": column 'force_total_x' in N: expected m for the training input 'strip_heave' (per_span "
                            "turns a 2D case's N into N/m; Fluent units come with FluentReportOptions::units)");
}

// Unevenly spaced rows (an adaptive time step) go through a finer uniform grid: a 0.2 Hz sine
// sampled at 0.05 s then 0.03 s brought to Ts = 0.075 s. Linear interpolation of the 0.05 s
// rows errs by at most h²/8·ω²·A = 0.05²/8 · (2π·0.2)² = 4.9e-4, and the filter (cut-off
// 3.3 Hz) passes 0.2 Hz with |H|² = 1 − 2e-10. The first and last second (three time constants
// of the cut-off) carry the filter's edge transient (0.037 at t = 0, where the sine starts on a
// slope that core/signal.h's even padding folds); inside, 3.1e-4 is seen, and 1e-3, twice the
// interpolation bound, leaves room for what remains of the transient.
TEST(ForceImport, UnevenRowsAreInterpolatedBeforeTheDecimation) {
  const fs::path d = scratch("uneven");
  const double w = 2 * std::numbers::pi * 0.2;
  std::string s = "time_s,lift_N_per_m\n";
  double t = 0;
  for (int k = 0; t < 6.0; ++k) {
    s += std::to_string(t) + "," + std::to_string(std::sin(w * t)) + "\n";
    t += t < 3.0 ? 0.05 : 0.03;
  }
  write(d / "uneven.csv", s);
  const ForceTable r = resample(read_force_csv(d / "uneven.csv"), 0.075);
  ASSERT_GE(r.rows(), 79u);
  for (std::size_t k = 0; k < r.rows(); ++k) {
    EXPECT_NEAR(r.time_s[k], 0.075 * double(k), 1e-12);
    if (r.time_s[k] < 1.0 || r.time_s[k] > r.time_s.back() - 1.0) continue;  // edge transients
    EXPECT_NEAR(r.column("lift_N_per_m")[k], std::sin(w * r.time_s[k]), 1e-3) << k;
  }
}

}  // namespace
}  // namespace panto::fit

# The long tests (more than 10 s) of each test executable, with their measured seconds: the
# larger of two whole-suite `ctest --test-dir build -j2` runs on the project's 2-core machine
# (Release, other builds running beside them, so upper bounds; the runs differed by up to
# 1.7×). tests/CMakeLists.txt turns them into the `long` label and a TIMEOUT of 4 × these
# seconds; every test not listed is `short`. When a test grows past 10 s or a listed one is
# renamed (ctest then stops naming it), re-measure and update the list:
#   ctest --test-dir build -j2 | grep -E 'Test +#' | sort -k7 -rn | head -20

set(PANTO_LONG_app_tests
  Studies.CylinderForcedAtRe185LocksOnWithThePapersForces   64
  Studies.SquareCylinderPaperShortForm                      56
  Studies.SpringCoupledRunKilledAnywhereContinues           34
  RomCommands.TrainInfoAndCheckOnASmallForcedRun            27
  Studies.VivCylinderChangRestartContinuesBitIdentically    20
  Studies.SquareCylinderLynShortForm                        16
  Studies.PantographCoupledRunKilledAnywhereContinues       16
  Studies.PanHeadCoupledShortForm                           15)

set(PANTO_LONG_hifi_tests
  Cavity.Re100MatchesGhia                                   36
  Cavity.Re1000MatchesGhia                                  11)

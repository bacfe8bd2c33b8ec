// Writes an OpenFOAM v1912 case (pimpleFoam + kOmegaSST) on exactly the grid, time step and
// schemes of a panto hifi case, so that both solvers run the same problem:
//   export_openfoam CASE.toml OUT_DIR [--set key=value ...]
// The O-grid becomes a one-cell-thick polyMesh (front and back patches "empty").
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "hifi/grid/grid_gen.h"
#include "hifi/run/hifi_case.h"
#include "hifi/flow/sst.h"

namespace fs = std::filesystem;
using panto::hifi::StructuredBlock;

namespace {

std::string header(const std::string& cls, const std::string& object, const std::string& location = "") {
  std::string h = "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class " + cls + ";\n";
  if (!location.empty()) h += "    location \"" + location + "\";\n";
  h += "    object " + object + ";\n}\n\n";
  return h;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

struct Face {
  std::vector<int> v;
  int owner, neighbour;
};

void write_polymesh(const fs::path& dir, const StructuredBlock& b, double dz) {
  const int ni = b.ni, nj = b.nj, layer = ni * (nj + 1);
  auto node = [&](int i, int j, int z) { return z * layer + (i % ni) + ni * j; };
  auto cell = [&](int i, int j) { return ((i % ni) + ni) % ni + ni * j; };
  std::vector<Face> internal, wall, far, sides;
  // face through edge a→b (counter-clockwise for its owner) as the quad (a0, b0, b1, a1)
  auto quad = [&](int ia, int ja, int ib, int jb) {
    return std::vector<int>{node(ia, ja, 0), node(ib, jb, 0), node(ib, jb, 1), node(ia, ja, 1)};
  };
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int c = cell(i, j);
      std::vector<std::pair<int, std::vector<int>>> up;  // neighbours with a higher index
      // right edge (i+1, j) → (i+1, j+1), neighbour (i+1, j)
      const int nr = cell(i + 1, j);
      if (nr > c) up.push_back({nr, quad(i + 1, j, i + 1, j + 1)});
      // left edge (i, j+1) → (i, j), neighbour (i−1, j): higher only across the seam
      const int nl = cell(i - 1, j);
      if (nl > c) up.push_back({nl, quad(i, j + 1, i, j)});
      // top edge (i+1, j+1) → (i, j+1)
      if (j + 1 < nj) up.push_back({cell(i, j + 1), quad(i + 1, j + 1, i, j + 1)});
      std::sort(up.begin(), up.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (auto& [n, v] : up) internal.push_back({v, c, n});
      if (j == 0) wall.push_back({quad(i, 0, i + 1, 0), c, -1});
      if (j == nj - 1) far.push_back({quad(i + 1, nj, i, nj), c, -1});
    }
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int c = cell(i, j);
      sides.push_back({{node(i, j, 0), node(i, j + 1, 0), node(i + 1, j + 1, 0), node(i + 1, j, 0)}, c, -1});
      sides.push_back({{node(i, j, 1), node(i + 1, j, 1), node(i + 1, j + 1, 1), node(i, j + 1, 1)}, c, -1});
    }
  std::string pts = header("vectorField", "points", "constant/polyMesh") + std::to_string(2 * layer) + "\n(\n";
  char buf[128];
  for (int z = 0; z < 2; ++z)
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i < ni; ++i) {
        std::snprintf(buf, sizeof buf, "(%.15g %.15g %.15g)\n", b.node(i, j).x(), b.node(i, j).y(), z * dz);
        pts += buf;
      }
  pts += ")\n";
  write(dir / "points", pts);
  std::vector<const std::vector<Face>*> groups = {&internal, &wall, &far, &sides};
  std::size_t total = 0;
  for (auto* g : groups) total += g->size();
  std::string faces = header("faceList", "faces", "constant/polyMesh") + std::to_string(total) + "\n(\n";
  std::string owner = header("labelList", "owner", "constant/polyMesh") + std::to_string(total) + "\n(\n";
  std::string neigh = header("labelList", "neighbour", "constant/polyMesh") + std::to_string(internal.size()) + "\n(\n";
  for (auto* g : groups)
    for (const auto& f : *g) {
      faces += "4(" + std::to_string(f.v[0]) + " " + std::to_string(f.v[1]) + " " + std::to_string(f.v[2]) + " " +
               std::to_string(f.v[3]) + ")\n";
      owner += std::to_string(f.owner) + "\n";
      if (f.neighbour >= 0) neigh += std::to_string(f.neighbour) + "\n";
    }
  write(dir / "faces", faces + ")\n");
  write(dir / "owner", owner + ")\n");
  write(dir / "neighbour", neigh + ")\n");
  const std::size_t s_wall = internal.size(), s_far = s_wall + wall.size(), s_side = s_far + far.size();
  std::string bnd = header("polyBoundaryMesh", "boundary", "constant/polyMesh") + "3\n(\n";
  bnd += "wall\n{\n    type wall;\n    inGroups 1(wall);\n    nFaces " + std::to_string(wall.size()) +
         ";\n    startFace " + std::to_string(s_wall) + ";\n}\n";
  bnd += "farfield\n{\n    type patch;\n    nFaces " + std::to_string(far.size()) + ";\n    startFace " +
         std::to_string(s_far) + ";\n}\n";
  bnd += "frontAndBack\n{\n    type empty;\n    inGroups 1(empty);\n    nFaces " + std::to_string(sides.size()) +
         ";\n    startFace " + std::to_string(s_side) + ";\n}\n)\n";
  write(dir / "boundary", bnd);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: export_openfoam CASE.toml OUT_DIR [--set key=value ...]\n";
    return 2;
  }
  try {
    panto::Config config = panto::Config::from_file(argv[1]);
    for (int a = 3; a + 1 < argc; a += 2)
      if (std::string(argv[a]) == "--set") config.apply_override(argv[a + 1]);
    const panto::hifi::HifiCase c = panto::hifi::HifiCase::from_config(config.root(), config);
    panto::hifi::OGridOptions opt;
    const panto::hifi::BodyGrid& b = c.bodies.front();
    const auto og = panto::hifi::o_grid(b.polygon, b.cells_around, b.cells_radial, b.first_cell_height_m,
                                        b.outer_radius_m, opt);
    const fs::path out = argv[2];
    const double D = c.reference_length_m, dz = 0.1 * D, U = c.speed_mps, dt = c.flow.dt_s;
    write_polymesh(out / "constant" / "polyMesh", og.block, dz);
    const panto::hifi::SstInlet inlet{c.turbulence_intensity, c.turbulence_length_scale_m, U};
    char buf[4096];
    std::snprintf(buf, sizeof buf,
                  "application pimpleFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\nendTime %.10g;\n"
                  "deltaT %.10g;\nwriteControl timeStep;\nwriteInterval 1000000;\npurgeWrite 0;\nwriteFormat binary;\n"
                  "writePrecision 10;\nwriteCompression off;\ntimeFormat general;\ntimePrecision 10;\n"
                  "runTimeModifiable false;\nadjustTimeStep no;\n"
                  "functions\n{\n    forceCoeffs\n    {\n        type forceCoeffs;\n        libs (\"libforces.so\");\n"
                  "        writeControl timeStep;\n        writeInterval 1;\n        patches (wall);\n"
                  "        rho rhoInf;\n        rhoInf %.10g;\n        liftDir (0 1 0);\n        dragDir (1 0 0);\n"
                  "        CofR (0 0 0);\n        pitchAxis (0 0 1);\n        magUInf %.10g;\n        lRef %.10g;\n"
                  "        Aref %.10g;\n    }\n}\n",
                  c.end_time_s, dt, c.density_kg_per_m3, U, D, D * dz);
    write(out / "system" / "controlDict", header("dictionary", "controlDict", "system") + buf);
    const char* conv = c.flow.convection == panto::hifi::ConvectionScheme::kCentral ? "Gauss linear"
                       : c.flow.convection == panto::hifi::ConvectionScheme::kUpwind ? "Gauss upwind"
                                                                                    : "Gauss linearUpwind grad(U)";
    std::snprintf(buf, sizeof buf,
                  "ddtSchemes { default backward; }\ngradSchemes { default Gauss linear; }\n"
                  "divSchemes\n{\n    default none;\n    div(phi,U) bounded %s;\n    div(phi,k) bounded Gauss upwind;\n"
                  "    div(phi,omega) bounded Gauss upwind;\n    div((nuEff*dev2(T(grad(U))))) Gauss linear;\n}\n"
                  "laplacianSchemes { default Gauss linear corrected; }\ninterpolationSchemes { default linear; }\n"
                  "snGradSchemes { default corrected; }\nwallDist { method meshWave; }\n",
                  conv);
    write(out / "system" / "fvSchemes", header("dictionary", "fvSchemes", "system") + buf);
    std::snprintf(buf, sizeof buf,
                  "solvers\n{\n    p\n    {\n        solver GAMG;\n        smoother GaussSeidel;\n        tolerance %.3g;\n"
                  "        relTol %.3g;\n    }\n    pFinal\n    {\n        $p;\n        relTol 0;\n    }\n"
                  "    \"(U|k|omega)(Final)?\"\n    {\n        solver smoothSolver;\n        smoother symGaussSeidel;\n"
                  "        tolerance 1e-8;\n        relTol 0;\n    }\n}\n"
                  "PIMPLE\n{\n    momentumPredictor %s;\n    nOuterCorrectors %d;\n    nCorrectors %d;\n"
                  "    nNonOrthogonalCorrectors 0;\n}\n",
                  c.flow.pressure.tolerance, c.flow.pressure_tolerance_nonfinal, c.flow.momentum_predictor ? "yes" : "no",
                  c.flow.outer_correctors, c.flow.correctors);
    write(out / "system" / "fvSolution", header("dictionary", "fvSolution", "system") + buf);
    std::snprintf(buf, sizeof buf, "transportModel Newtonian;\nnu %.10g;\n", c.nu_m2ps);
    write(out / "constant" / "transportProperties", header("dictionary", "transportProperties", "constant") + buf);
    write(out / "constant" / "turbulenceProperties",
          header("dictionary", "turbulenceProperties", "constant") +
              (c.sst ? "simulationType RAS;\nRAS\n{\n    RASModel kOmegaSST;\n    turbulence on;\n    printCoeffs off;\n}\n"
                     : "simulationType laminar;\n"));
    auto field = [&](const std::string& name, const std::string& cls, const std::string& dim, const std::string& internal,
                     const std::string& wall, const std::string& far) {
      write(out / "0" / name, header(cls, name, "0") + "dimensions " + dim + ";\ninternalField uniform " + internal +
                                  ";\nboundaryField\n{\n    wall\n    {\n" + wall + "    }\n    farfield\n    {\n" + far +
                                  "    }\n    frontAndBack\n    {\n        type empty;\n    }\n}\n");
    };
    std::snprintf(buf, sizeof buf, "(%.10g 0 0)", U);
    const std::string Uv = buf;
    std::snprintf(buf, sizeof buf, "(%.10g %.10g 0)", U, c.start_cross_flow * U);  // flow.start_cross_flow
    const std::string U0 = buf;
    field("U", "volVectorField", "[0 1 -1 0 0 0 0]", U0, "        type noSlip;\n",
          "        type freestreamVelocity;\n        freestreamValue uniform " + Uv + ";\n");
    field("p", "volScalarField", "[0 2 -2 0 0 0 0]", "0", "        type zeroGradient;\n",
          "        type freestreamPressure;\n        freestreamValue uniform 0;\n");
    if (c.sst) {
      const std::string k = std::to_string(inlet.k()), w = std::to_string(inlet.omega());
      field("k", "volScalarField", "[0 2 -2 0 0 0 0]", k, "        type fixedValue;\n        value uniform 1e-14;\n",
            "        type inletOutlet;\n        inletValue uniform " + k + ";\n        value uniform " + k + ";\n");
      field("omega", "volScalarField", "[0 0 -1 0 0 0 0]", w, "        type omegaWallFunction;\n        value uniform " + w + ";\n",
            "        type inletOutlet;\n        inletValue uniform " + w + ";\n        value uniform " + w + ";\n");
      field("nut", "volScalarField", "[0 2 -1 0 0 0 0]", "0", "        type nutLowReWallFunction;\n        value uniform 0;\n",
            "        type calculated;\n        value uniform 0;\n");
    }
    std::cout << "wrote " << out.string() << ": " << og.block.ni * og.block.nj << " cells, dt " << dt << " s, "
              << c.steps() << " steps\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "export_openfoam: " << e.what() << "\n";
    return 1;
  }
}

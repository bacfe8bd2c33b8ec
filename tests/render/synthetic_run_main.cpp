// Writes a synthetic run directory and its images and report, for looking at the output
// and for scripts/check_report_browser.sh:  render_synthetic_run DIR [pcs|hifi|sweep1|sweep2]
#include <exception>
#include <iostream>
#include <string>

#include "render/run_products.h"
#include "synthetic_run.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: render_synthetic_run DIR [pcs|hifi|sweep1|sweep2]\n";
    return 2;
  }
  const std::string kind = argc > 2 ? argv[2] : "pcs";
  try {
    if (kind == "pcs")
      panto::render::test::write_pcs_run(argv[1]);
    else if (kind == "hifi")
      panto::render::test::write_hifi_run(argv[1]);
    else if (kind == "sweep1" || kind == "sweep2")
      panto::render::test::write_sweep_run(argv[1], kind == "sweep1" ? 1 : 2);
    else
      throw std::invalid_argument("kind = \"" + kind + "\": expected pcs, hifi, sweep1 or sweep2");
    for (const auto& p : panto::render::render_run(argv[1])) std::cout << p.string() << "\n";
    std::cout << panto::render::write_report(argv[1]).string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

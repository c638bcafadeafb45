// orca_conformance CASES.csv: agent 0's new velocity for every case, as
// case_id,new_vx,new_vy,new_vz on standard output (format in orcamesh/orca/conformance.hpp).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "orcamesh/orca/conformance.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Runs the orcamesh ORCA solver on RVO2-3D conformance cases (CSV) and prints "
               "case_id,new_vx,new_vy,new_vz per case."};
  std::string path;
  app.add_option("CASES", path, "CSV file of cases (header with named columns)")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);

  std::ifstream in(path);
  if (!in) {
    std::cerr << "orca_conformance: cannot open " << path << "\n";
    return 2;
  }
  try {
    const auto cases = orcamesh::orca::read_conformance_csv(in);
    std::printf("case_id,new_vx,new_vy,new_vz\n");
    int refused = 0;
    for (const auto& c : cases) {
      const auto out = orcamesh::orca::run_conformance_case(c);
      if (out.status == orcamesh::orca::Status::kRefused) {
        std::cerr << "orca_conformance: case " << c.case_id << " refused: " << out.refusal_reason << "\n";
        ++refused;
        continue;
      }
      std::printf("%s,%.9g,%.9g,%.9g\n", c.case_id.c_str(), out.new_velocity_mps.x(), out.new_velocity_mps.y(),
                  out.new_velocity_mps.z());
    }
    return refused == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "orca_conformance: " << e.what() << "\n";
    return 2;
  }
}

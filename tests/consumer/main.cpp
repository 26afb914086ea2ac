// Uses the installed library: exits 0 when the model finds the paper's 11 controllable sets.
#include <faultnav/robot/fault_set.hpp>
#include <faultnav/robot/mecanum_dynamics.hpp>
#include <iostream>

int main() {
  const faultnav::MecanumModel model{faultnav::RobotParameters{}};
  int controllable = 0;
  for (const auto set : faultnav::all_fault_sets()) controllable += faultnav::analyze(model, set).controllable ? 1 : 0;
  std::cout << "faultnav consumer: " << controllable << " controllable fault sets\n";
  return controllable == 11 ? 0 : 1;
}

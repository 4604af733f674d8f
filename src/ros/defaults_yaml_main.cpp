// iaco3d_defaults_yaml — prints config/iaco3d.yaml (every parameter with the library's default),
// generated from the Options tables:  rosrun iaco3d iaco3d_defaults_yaml > config/iaco3d.yaml
#include <iostream>

#include "options_table.hpp"

int main() {
  std::cout << iaco3d::ros1::defaultsYaml();
  return 0;
}

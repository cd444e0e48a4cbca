// A user's program: uses the installed headers and libraries of several modules.
#include <vw/vw.h>

#include <iostream>

int main() {
  try {
    vw::vw_throw(vw::IOErr() << "Unable to open \"" << "nothing.png" << "\"");
  } catch (vw::IOErr const& e) {
    std::cout << "caught: " << e.what() << "\n";
  }
  std::cout << "vw consumer: ok\n";
  return 0;
}

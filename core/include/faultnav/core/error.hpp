#pragma once
//! The one exception type of faultnav: thrown by loading and configuration, never by the
//! control loop (which returns an outcome instead).

#include <stdexcept>
#include <string>

namespace faultnav {

//! Bad input or configuration; the message names the file and the field.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace faultnav

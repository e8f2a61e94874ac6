#include "exit_code.hpp"

#include <exception>
#include <iostream>

#include "millsim/core/error.hpp"

namespace millsim::app {

int exit_code_of(const std::function<int()>& command) {
  try {
    return command();
  } catch (const InputError& e) {
    std::cerr << "millsim: input error: " << e.what() << "\n";
    return kExitInputError;
  } catch (const InstabilityError& e) {
    std::cerr << "millsim: the run became unstable: " << e.what() << "\n";
    return kExitInstability;
  } catch (const std::exception& e) {
    std::cerr << "millsim: error: " << e.what() << "\n";
    return kExitRuntimeError;
  }
}

}  // namespace millsim::app

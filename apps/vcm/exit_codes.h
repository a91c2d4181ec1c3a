// apps/vcm/exit_codes.h — a step of a command and the exit code it ends with (conventions.md:
// 0 success · 1 usage error · 2 unreadable or invalid input · 3 output cannot be written ·
// 4 internal error). In: a callable that returns an exit code (or nothing: 0) or throws. Out: the
// code and the line to print on stderr, so that main() and the processes of an MPI run
// (mpi_session.h, which must agree on one outcome before printing it once) map errors alike.
#pragma once

#include "vcm/errors.h"

#include <exception>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace vcm::cli {

/// How a step ended: its exit code and, for a failure, the line printed as "vcm: <message>".
struct Outcome {
  int exit_code = 0;
  std::string message;  //!< empty when there is nothing to say
};

/// Runs `step` and maps what it throws to the exit codes: std::invalid_argument 1, InputError 2,
/// OutputError 3, Interrupted 130 (128 + SIGINT, as a shell reports Ctrl-C), any other
/// exception 4 ("internal error: ...").
template <class Step>
Outcome outcome_of(Step&& step) {
  try {
    if constexpr (std::is_void_v<std::invoke_result_t<Step>>) {
      std::forward<Step>(step)();
      return {};
    } else {
      return {std::forward<Step>(step)(), {}};
    }
  } catch (const std::invalid_argument& error) {
    return {1, error.what()};
  } catch (const InputError& error) {
    return {2, error.what()};
  } catch (const OutputError& error) {
    return {3, error.what()};
  } catch (const Interrupted&) {
    return {130, "interrupted: no output written, temporary files removed"};
  } catch (const std::exception& error) {
    return {4, std::string("internal error: ") + error.what()};
  }
}

}  // namespace vcm::cli

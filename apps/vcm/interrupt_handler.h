// apps/vcm/interrupt_handler.h — Ctrl-C (SIGINT) and SIGTERM during a run: recorded while an
// InterruptHandler lives, and turned into vcm::Interrupted at the run's next check, so that the
// run unwinds and removes what it was writing (the output's temporary file, an out-of-core run's
// temporary folder) and the program exits 130 (exit_codes.h). Without a handler the signal would
// end the process at once and leave those files behind.
#pragma once

#include "vcm/pipeline/estimate.h"

namespace vcm::cli {

/// Installs the handlers for its lifetime (the previous ones come back after).
class InterruptHandler {
 public:
  InterruptHandler();
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
  ~InterruptHandler();

  /// Whether a signal arrived since the handler was installed.
  [[nodiscard]] static bool interrupted();

 private:
  void (*previous_interrupt_)(int);
  void (*previous_terminate_)(int);
};

/// `progress` (may be null) preceded by the check: throws vcm::Interrupted once a signal arrived.
/// The stages report progress often (every few thousand points), so a run stops within moments.
[[nodiscard]] StageProgress stop_when_interrupted(StageProgress progress);

}  // namespace vcm::cli

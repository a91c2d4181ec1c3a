// apps/vcm/interrupt_handler.cpp — see interrupt_handler.h.
#include "interrupt_handler.h"

#include "vcm/errors.h"

#include <csignal>

namespace vcm::cli {
namespace {

// What a signal handler may do: set a flag of this type (the C and C++ standards' rule).
volatile std::sig_atomic_t interrupt_signal = 0;

extern "C" void record_interrupt(int signal_number) { interrupt_signal = signal_number; }

}  // namespace

InterruptHandler::InterruptHandler() {
  interrupt_signal = 0;
  previous_interrupt_ = std::signal(SIGINT, record_interrupt);
  previous_terminate_ = std::signal(SIGTERM, record_interrupt);
}

InterruptHandler::~InterruptHandler() {
  std::signal(SIGINT, previous_interrupt_);
  std::signal(SIGTERM, previous_terminate_);
}

bool InterruptHandler::interrupted() { return interrupt_signal != 0; }

StageProgress stop_when_interrupted(StageProgress progress) {
  return [progress = std::move(progress)](std::string_view stage, std::size_t done, std::size_t total) {
    if (InterruptHandler::interrupted()) throw Interrupted("interrupted");
    if (progress) progress(stage, done, total);
  };
}

}  // namespace vcm::cli

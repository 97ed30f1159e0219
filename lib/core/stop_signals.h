// SIGINT and SIGTERM as a request to stop: while a StopSignals lives they
// only set a flag, which the job polls between steps to stop cleanly
// (checkpoint, files closed); the previous handlers come back after.
#pragma once

namespace screwdem {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// The signal that asked to stop, 0 while none has.
  static int requested();

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

}  // namespace screwdem

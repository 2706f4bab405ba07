// isactl's exit codes (client/README.md): what went wrong, for scripts.
#pragma once

namespace isactl {

enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,            // anything else (a DDS failure, an internal error)
  kExitUsage = 2,            // bad command line
  kExitRejected = 3,         // the service rejected a request (REJECTED_*: code and reason)
  kExitTimeout = 4,          // no service, or no answer within --timeout-s
  kExitUnknownActuator = 5,  // no Status of --actuator on the domain within --timeout-s
  kExitAborted = 6,          // a motion was accepted, then ABORTED
  kExitInterrupted = 130,    // SIGINT / SIGTERM during a motion (which isactl then stopped)
};

}  // namespace isactl

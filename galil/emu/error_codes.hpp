// The error codes the emulator latches after a '?' and TC reports (galil.md §1.5, §2.8):
// each with the text TC1 gives. The codes are the DMC-40x0's; which command raises which
// code is the emulator's choice where the brief could not say (galil.md §7), and each choice
// is named here once.
#pragma once

#include <cstdint>
#include <string_view>

namespace kurmet::galil::emu {

enum class ErrorCode : std::uint8_t {
  kNone = 0,
  kUnrecognizedCommand = 1,  // an unknown or lower-case command (case 2)
  kOperandError = 4,         // a malformed argument list or axis list
  kNumberOutOfRange = 6,     // any value outside its range (case 8)
  /// Choice: CM while a contour is in progress (the contour must end first).
  kNotValidWhenContouring = 18,
  /// Choice: CD with no contour in progress (before CM, or after its terminator, case 24).
  kNotValidWhenNotRunning = 8,
  kUndefinedLabel = 10,         // XQ of a label the downloaded program does not have
  kDownloadWhileRunning = 17,   // DL while a program thread runs (HX it first)
  kSegmentBufferFull = 32,      // choice: CD while _CM = 0 (case 26)
  kNotAValidNumber = 83,        // a field that is not a number
  kTooManyVariables = 67,       // a new variable beyond kMaxVariables
  kClosedEthernetHandle = 126,  // DR to a handle that is not open
  kHandleMustBeUdp = 133,       // DR to a TCP handle: records go out as UDP datagrams
};

/// TC1's text for a code ("Unrecognized command"); "No error" for kNone.
std::string_view ErrorText(ErrorCode code);

}  // namespace kurmet::galil::emu

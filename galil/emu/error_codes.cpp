#include "galil/emu/error_codes.hpp"

namespace kurmet::galil::emu {

std::string_view ErrorText(ErrorCode code) {
  // The DMC-40x0's texts (galil.md §2.8).
  switch (code) {
    case ErrorCode::kNone:
      return "No error";
    case ErrorCode::kUnrecognizedCommand:
      return "Unrecognized command";
    case ErrorCode::kOperandError:
      return "Operand error";
    case ErrorCode::kNumberOutOfRange:
      return "Number out of range";
    case ErrorCode::kNotValidWhenContouring:
      return "Command not valid when contouring";
    case ErrorCode::kNotValidWhenNotRunning:
      return "Command not valid while not running";
    case ErrorCode::kUndefinedLabel:
      return "Empty program line or undefined label";
    case ErrorCode::kDownloadWhileRunning:
      return "ED, BN and DL not valid while program running";
    case ErrorCode::kSegmentBufferFull:
      return "Segment buffer full";
    case ErrorCode::kNotAValidNumber:
      return "Not a valid number";
    case ErrorCode::kTooManyVariables:
      return "Too many arrays or variables";
    case ErrorCode::kClosedEthernetHandle:
      return "Closed Ethernet handle";
    case ErrorCode::kHandleMustBeUdp:
      return "Handle must be UDP";
  }
  return "Unknown error";
}

}  // namespace kurmet::galil::emu

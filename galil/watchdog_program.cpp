#include "galil/watchdog_program.hpp"

#include <array>
#include <string_view>

namespace kurmet::galil {

std::string WatchdogDownload() {
  // Thread 1 polls as fast as it runs. kwt is the TIME (servo samples) the queue was last
  // seen in use (_CM < 511 free slots) or the host not streaming (kwarm 0): the motors go off
  // once TIME has run kwdog samples past it. A command error in the program (#CMDERR) turns
  // them off too rather than leave the thread halted.
  static constexpr std::array<std::string_view, 19> kLines = {
      "#KWATCH",
      "kwdtrip=0;kwt=TIME",
      "#KWLOOP",
      "IF ((_CM=511)&(kwarm=1))",
      "IF ((TIME-kwt)>=kwdog)",
      "MO;kwarm=0",
      "kwdtrip=1;kwdtime=TIME",
      "ENDIF",
      "ELSE",
      "kwt=TIME",
      "ENDIF",
      "JP #KWLOOP",
      "EN",
      "#TCPERR",
      "MO;kwarm=0;kwdtrip=1;kwdtime=TIME",
      "RE",
      "#CMDERR",
      "MO;kwarm=0;kwdtrip=1;kwdtime=TIME",
      "EN",
  };

  std::string text = "DL\r";
  for (std::string_view line : kLines) {
    text += line;
    text += '\r';
  }
  text += "\\\r";
  return text;
}

}  // namespace kurmet::galil

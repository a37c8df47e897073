#include "galil/watchdog_program.hpp"

#include <array>
#include <string_view>

namespace kurmet::galil {

std::string WatchdogDownload() {
  // Thread 1 polls once a sample (WT 0 yields to the next sample). kwdn counts the samples
  // the buffer has been empty (_CM = 511 free slots) while the host streams.
  static constexpr std::array<std::string_view, 18> kLines = {
      "#KWATCH",
      "kwdtrip=0;kwdn=0",
      "#KWLOOP",
      "IF ((_CM=511)&(kwarm=1))",
      "kwdn=kwdn+1",
      "ELSE",
      "kwdn=0",
      "ENDIF",
      "IF (kwdn>=kwdog)",
      "MO;kwarm=0;kwdn=0",
      "kwdtrip=1;kwdtime=TIME",
      "ENDIF",
      "WT 0",
      "JP #KWLOOP",
      "EN",
      "#TCPERR",
      "MO;kwarm=0;kwdtrip=1;kwdtime=TIME",
      "RE",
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

// The controller-side watchdog (issue 12's safety): a program the link downloads (DL) and
// starts (XQ #KWATCH) at connect, so that the motors stop when the host goes silent, even
// when the host is dead and nothing can be sent any more. The link keeps a few contour
// segments queued and marks the contour armed (kwarm=1) while it streams; when the buffer
// runs empty while armed for kwdog samples, or the Ethernet handle errs (#TCPERR), the
// program turns every motor off and records the trip (kwdtrip=1, kwdtime=TIME).
//
// galil-emu implements this one program natively (it interprets no DMC code); its
// condition is the same one: a contour running with its buffer empty and no terminator.
// The program text is written to the DMC-40x0 manuals' syntax and not yet run on a
// controller.
#pragma once

#include <string>

namespace kurmet::galil {

/// The label XQ starts, and the program thread it runs on (HX halts it before a download).
inline constexpr char kWatchdogLabel[] = "#KWATCH";
inline constexpr char kWatchdogThread[] = "1";
/// The variables the program reads and writes (the host sets kwdog and kwarm).
inline constexpr char kWatchdogSamplesVariable[] = "kwdog";
inline constexpr char kWatchdogArmedVariable[] = "kwarm";
inline constexpr char kWatchdogTripVariable[] = "kwdtrip";
inline constexpr char kWatchdogTripTimeVariable[] = "kwdtime";

/// The DL body: the program's lines, each ending with CR, then the line "\" that ends a
/// download; every line within 80 characters.
std::string WatchdogDownload();

}  // namespace kurmet::galil

// galil-emu over loopback sockets (galil.md §6 cases 9, 11, 12, 18, 19, 29, 30): the binary
// started as the link starts it, a few commands, QR read by its length, DR datagrams with
// the sample number advancing by n, the ninth connection refused, IHT=>-3, fragmented
// replies read back through the protocol layer's ReplyParser, and bad options.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "galil/data_record.hpp"
#include "galil/reply_parser.hpp"
#include "tests/listening_process.hpp"

namespace {

using namespace std::chrono_literals;
namespace galil = kurmet::galil;

constexpr char kEmulator[] = KURMET_GALIL_EMU_PATH;

/// galil-emu started with args (tests/listening_process.hpp: its port from the listening
/// line, SIGKILLed at the end if it still runs).
kurmet::testing::ListeningProcess StartEmulator(const std::vector<std::string>& args) {
  return kurmet::testing::ListeningProcess(kEmulator, args);
}

sockaddr_in Loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

int Connect(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  const sockaddr_in a = Loopback(port);
  EXPECT_EQ(connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
  timeval timeout{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  return fd;
}

/// Sends a command line and reads exactly `bytes` reply bytes (or what came in 10 s).
std::string Ask(int fd, const std::string& line, std::size_t bytes) {
  const std::string out = line + "\r";
  EXPECT_EQ(send(fd, out.data(), out.size(), MSG_NOSIGNAL), static_cast<ssize_t>(out.size()));
  std::string reply;
  while (reply.size() < bytes) {
    char buffer[512];
    const ssize_t n = recv(fd, buffer, std::min(sizeof buffer, bytes - reply.size()), 0);
    if (n <= 0) break;
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  return reply;
}

/// Sends a command line and reads until the reply ends with "\r\n:" (or 10 s pass).
std::string AskText(int fd, const std::string& line) {
  const std::string out = line + "\r";
  send(fd, out.data(), out.size(), MSG_NOSIGNAL);
  std::string reply;
  while (reply.size() < 3 || reply.substr(reply.size() - 3) != "\r\n:") {
    char buffer[512];
    const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  return reply;
}

/// Whether the peer closed (EOF or reset) within 10 s.
bool Closed(int fd) {
  char c;
  const ssize_t n = recv(fd, &c, 1, 0);
  return n == 0 || (n < 0 && errno == ECONNRESET);
}

TEST(EmuServer, CommandsRecordsAndHandles) {
  auto emu = StartEmulator({"--listen", "127.0.0.1:0"});
  ASSERT_GT(emu.port(), 0);
  const int a = Connect(emu.port());
  EXPECT_EQ(Ask(a, "\x12\x16", 21), "DMC4040 Rev 1.2emu\r\n:");
  EXPECT_EQ(Ask(a, "WH", 6), "IHA\r\n:");
  EXPECT_EQ(Ask(a, "SHA;SHB", 2), "::");
  const std::string qr = Ask(a, "QR", galil::kRecordBytes + 1);
  ASSERT_EQ(qr.size(), 227u);
  EXPECT_EQ(qr.substr(0, 4), std::string("\x87\x0F\xE2\x00", 4));
  EXPECT_EQ(qr.back(), ':');

  // Case 11: a UDP peer takes the next handle; WH answers in one datagram.
  const int udp = socket(AF_INET, SOCK_DGRAM, 0);
  timeval timeout{10, 0};
  setsockopt(udp, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  const sockaddr_in to = Loopback(emu.port());
  sendto(udp, "WH\r", 3, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  char datagram[512];
  ssize_t n = recv(udp, datagram, sizeof datagram, 0);
  ASSERT_EQ(std::string(datagram, static_cast<std::size_t>(std::max<ssize_t>(n, 0))), "IHB\r\n:");

  // Cases 18-19: DR 2 to handle B (index 1): 226-byte datagrams, sample number + 2 each.
  EXPECT_EQ(Ask(a, "DR 2,1", 1), ":");
  std::vector<int> samples;
  for (int i = 0; i < 20; ++i) {
    n = recv(udp, datagram, sizeof datagram, 0);
    ASSERT_EQ(n, 226);
    const auto record = galil::DecodeDataRecord(
        std::span(reinterpret_cast<const std::uint8_t*>(datagram), static_cast<std::size_t>(n)));
    ASSERT_TRUE(record.ok()) << record.problem();
    samples.push_back(record.value().sample_number);
  }
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_EQ(static_cast<std::uint16_t>(samples[i] - samples[i - 1]), 2) << i;
  }
  EXPECT_EQ(Ask(a, "DR 0", 1), ":");
  std::this_thread::sleep_for(50ms);
  int late = 0;
  while (recv(udp, datagram, sizeof datagram, MSG_DONTWAIT) > 0) ++late;
  EXPECT_LE(late, 1);  // one may have been in flight

  // Case 29: six more TCP handles fill C-H; the ninth master is refused.
  std::vector<int> others;
  for (int i = 0; i < 6; ++i) {
    others.push_back(Connect(emu.port()));
    EXPECT_EQ(Ask(others.back(), "WH", 6),
              std::string("IH") + static_cast<char>('C' + i) + "\r\n:");
  }
  const int ninth = Connect(emu.port());
  EXPECT_TRUE(Closed(ninth));
  close(ninth);
  const std::string th = AskText(a, "TH");
  EXPECT_EQ(th.find("AVAILABLE"), std::string::npos) << th;
  EXPECT_EQ(Ask(a, "IHT=>-3", 1), ":");
  for (int fd : others) {
    EXPECT_TRUE(Closed(fd));
    close(fd);
  }
  EXPECT_EQ(Ask(a, "WH", 6), "IHA\r\n:");
  close(udp);
  close(a);
  EXPECT_EQ(emu.SignalAndWait(SIGTERM, std::chrono::seconds(30)), 0);
}

TEST(EmuServer, FragmentedRepliesParseWhole) {
  auto emu = StartEmulator({"--listen", "127.0.0.1:0", "--fragment-replies", "--speed", "0.5"});
  ASSERT_GT(emu.port(), 0);
  const int fd = Connect(emu.port());
  galil::ReplyParser parser;
  const std::string lines = "TPA\rQR\rbg\rMG _CM\rKP 1,2,3,4;KP ?,?,?,?\r";
  for (galil::ReplyFormat f :
       {galil::ReplyFormat::kText, galil::ReplyFormat::kRecord, galil::ReplyFormat::kText,
        galil::ReplyFormat::kText, galil::ReplyFormat::kText, galil::ReplyFormat::kText}) {
    parser.Expect(f);
  }
  send(fd, lines.data(), lines.size(), MSG_NOSIGNAL);
  int reads = 0;
  while (parser.outstanding() > 0 && !parser.failed()) {
    char buffer[512];
    const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
    ASSERT_GT(n, 0);
    ++reads;
    parser.Feed(std::string_view(buffer, static_cast<std::size_t>(n)));
  }
  ASSERT_FALSE(parser.failed()) << parser.failure();
  EXPECT_GT(reads, 10);  // it did come in pieces
  EXPECT_EQ(parser.NextReply()->kind, galil::Reply::Kind::kValue);
  const auto record = parser.NextReply();
  ASSERT_EQ(record->kind, galil::Reply::Kind::kRecord);
  EXPECT_TRUE(galil::DecodeDataRecord(record->record).ok());
  EXPECT_EQ(parser.NextReply()->kind, galil::Reply::Kind::kRejected);
  EXPECT_EQ(parser.NextReply()->text, " 511.0000");
  EXPECT_EQ(parser.NextReply()->kind, galil::Reply::Kind::kAcknowledged);
  EXPECT_EQ(parser.NextReply()->text, "1, 2, 3, 4");
  close(fd);
}

/// Exit status and stderr of galil-emu run with bad args.
std::pair<int, std::string> RunBad(const std::vector<std::string>& args) {
  std::string command = std::string(kEmulator);
  for (const std::string& a : args) command += " '" + a + "'";
  command += " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  std::string out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, p) != nullptr) out += buffer;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(EmuServer, BadOptionsExitWithStatus2) {
  auto [status, message] = RunBad({"--listen", "127.0.0.1:0", "--speed", "0"});
  EXPECT_EQ(status, 2);
  EXPECT_NE(message.find("--speed"), std::string::npos) << message;
  std::tie(status, message) = RunBad({"--listen", "127.0.0.1:99999"});
  EXPECT_EQ(status, 2);
  EXPECT_NE(message.find("[0, 65535]"), std::string::npos) << message;
  std::tie(status, message) = RunBad({"--listen", "127.0.0.1:0", "--galil-set", "servo.kp=5000"});
  EXPECT_EQ(status, 2);
  EXPECT_NE(message.find("servo.kp"), std::string::npos) << message;
  std::tie(status, message) =
      RunBad({"--listen", "127.0.0.1:0", "--plant-set", "amplifier.peak_current_a=-1"});
  EXPECT_EQ(status, 2);
  EXPECT_NE(message.find("amplifier.peak_current_a"), std::string::npos) << message;
}

}  // namespace

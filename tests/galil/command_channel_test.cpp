// The command channel (galil/command_channel.hpp) against a scripted controller on a
// loopback socket: every reply of a download and its sentinel arriving in one segment, a
// rejection read with TC1, a reply that never comes, a controller that hangs up.
#include "galil/command_channel.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <functional>
#include <map>
#include <string>
#include <thread>

namespace kurmet::galil {
namespace {

/// A one-connection TCP server on 127.0.0.1 that answers each CR-terminated line with the
/// script's bytes for it (nothing for a line not in the script), each answer in one send.
/// A line's answer is sent once its line is whole, so several lines in one segment get their
/// answers one after the other; "DL" collects lines up to "\" and answers them all at once.
class ScriptedController {
 public:
  explicit ScriptedController(std::map<std::string, std::string> script)
      : script_(std::move(script)) {
    listener_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address);
    listen(listener_, 1);
    socklen_t length = sizeof address;
    getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    thread_ = std::thread([this] { Serve(); });
  }
  ~ScriptedController() {
    shutdown(listener_, SHUT_RDWR);
    close(listener_);
    thread_.join();
  }
  int port() const { return port_; }

 private:
  void Serve() {
    const int fd = accept(listener_, nullptr, nullptr);
    if (fd < 0) return;
    std::string pending, download;
    bool downloading = false;
    char buffer[512];
    for (;;) {
      const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      pending.append(buffer, static_cast<std::size_t>(n));
      for (std::size_t end; (end = pending.find('\r')) != std::string::npos;) {
        const std::string line = pending.substr(0, end);
        pending.erase(0, end + 1);
        if (line == "DL") {
          downloading = true;
          continue;
        }
        if (downloading && line != "\\") continue;
        const std::string key = downloading ? "DL" : line;
        downloading = false;
        const auto answer = script_.find(key);
        if (answer == script_.end()) continue;
        if (answer->second == "<hang up>") {
          close(fd);
          return;
        }
        send(fd, answer->second.data(), answer->second.size(), MSG_NOSIGNAL);
      }
    }
    close(fd);
  }

  std::map<std::string, std::string> script_;
  int listener_ = -1;
  int port_ = 0;
  std::thread thread_;
};

TEST(CommandChannel, ADownloadsRepliesInOneSegmentLeaveTheLaterRepliesInStep) {
  // The download's two acknowledgements and the sentinel's value come in one segment; the
  // TC1 after a later rejection must still be read as an error code, not as text.
  ScriptedController controller({{"DL", ""},
                                 {"MG 31415", ":: 31415.0000\r\n:"},
                                 {"CD 1,1,1,1", "?"},
                                 {"TC1", "8 Command not valid while not running\r\n:"}});
  CommandChannel channel;
  ASSERT_TRUE(channel.Connect("127.0.0.1", controller.port(), 1.0).ok());
  ASSERT_TRUE(channel.SendUncounted("DL\r#A\rEN\r\\\r", 1.0).ok());
  const Result<bool> rejected = channel.Command("CD 1,1,1,1", 1.0);
  ASSERT_FALSE(rejected.ok());
  EXPECT_NE(rejected.problem().find("'CD 1,1,1,1' rejected: 8 Command not valid while not running"),
            std::string::npos)
      << rejected.problem();
}

TEST(CommandChannel, ARejectedDownloadIsAProblem) {
  ScriptedController controller({{"DL", "?"}, {"MG 31415", " 31415.0000\r\n:"}});
  CommandChannel channel;
  ASSERT_TRUE(channel.Connect("127.0.0.1", controller.port(), 1.0).ok());
  const Result<bool> sent = channel.SendUncounted("DL\r#A\r\\\r", 1.0);
  ASSERT_FALSE(sent.ok());
  EXPECT_NE(sent.problem().find("the download was rejected"), std::string::npos) << sent.problem();
}

TEST(CommandChannel, AReplyThatNeverComesClosesTheChannel) {
  ScriptedController controller(std::map<std::string, std::string>{{"QZ", "4, 52, 26, 36\r\n:"}});
  CommandChannel channel;
  ASSERT_TRUE(channel.Connect("127.0.0.1", controller.port(), 1.0).ok());
  ASSERT_EQ(channel.Query("QZ", 1.0).value(), "4, 52, 26, 36");
  const Result<bool> silent = channel.Command("SH ABCD", 0.05);
  ASSERT_FALSE(silent.ok());
  EXPECT_NE(silent.problem().find("no reply within the timeout"), std::string::npos)
      << silent.problem();
  EXPECT_FALSE(channel.open());
}

TEST(CommandChannel, AControllerThatHangsUpIsAProblemNamingIt) {
  ScriptedController controller(std::map<std::string, std::string>{{"SH ABCD", "<hang up>"}});
  CommandChannel channel;
  ASSERT_TRUE(channel.Connect("127.0.0.1", controller.port(), 1.0).ok());
  const Result<bool> lost = channel.Command("SH ABCD", 1.0);
  ASSERT_FALSE(lost.ok());
  EXPECT_NE(lost.problem().find("closed the connection"), std::string::npos) << lost.problem();
  EXPECT_NE(lost.problem().find("127.0.0.1:" + std::to_string(controller.port())),
            std::string::npos);
}

TEST(CommandChannel, CommandsAreOneLineOfTextWithinEightyCharacters) {
  ScriptedController controller(std::map<std::string, std::string>{});
  CommandChannel channel;
  ASSERT_TRUE(channel.Connect("127.0.0.1", controller.port(), 1.0).ok());
  EXPECT_FALSE(channel.Command("SH;MO", 1.0).ok());
  EXPECT_FALSE(channel.Command("SH\rMO", 1.0).ok());
  EXPECT_FALSE(channel.Command(std::string(81, 'A'), 1.0).ok());
}

}  // namespace
}  // namespace kurmet::galil

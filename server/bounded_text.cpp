#include "server/bounded_text.hpp"

namespace kurmet::server {
namespace {

constexpr char kEllipsis[] = "\u2026";

// The length of the valid UTF-8 character at text[at], 0 if none starts there (RFC 3629:
// no overlong forms, no surrogates, nothing above U+10FFFF).
std::size_t CharacterLength(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) {
    return at + i < text.size() ? static_cast<unsigned char>(text[at + i]) : 0u;
  };
  const auto continuation = [&](std::size_t i, unsigned lo = 0x80, unsigned hi = 0xBF) {
    return byte(i) >= lo && byte(i) <= hi;
  };
  const unsigned lead = byte(0);
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) return continuation(1) ? 2 : 0;
  if (lead >= 0xE0 && lead <= 0xEF) {
    const unsigned lo = lead == 0xE0 ? 0xA0 : 0x80;
    const unsigned hi = lead == 0xED ? 0x9F : 0xBF;
    return continuation(1, lo, hi) && continuation(2) ? 3 : 0;
  }
  if (lead >= 0xF0 && lead <= 0xF4) {
    const unsigned lo = lead == 0xF0 ? 0x90 : 0x80;
    const unsigned hi = lead == 0xF4 ? 0x8F : 0xBF;
    return continuation(1, lo, hi) && continuation(2) && continuation(3) ? 4 : 0;
  }
  return 0;
}

void AppendEscaped(unsigned char byte, std::string& out) {
  constexpr char kHex[] = "0123456789ABCDEF";
  out += "\\x";
  out += kHex[byte >> 4];
  out += kHex[byte & 0xF];
}

bool IsContinuation(char c) {
  return (static_cast<unsigned char>(c) & 0xC0) == 0x80;
}

// The largest cut <= at that does not split a character of valid UTF-8 text.
std::size_t BoundaryAtOrBefore(const std::string& text, std::size_t at) {
  while (at > 0 && at < text.size() && IsContinuation(text[at])) --at;
  return at;
}

std::string SizeNote(std::size_t bytes) {
  return " (" + std::to_string(bytes) + " bytes)";
}

}  // namespace

std::string Printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t length = CharacterLength(text, at);
    const auto byte = static_cast<unsigned char>(text[at]);
    if (length == 0 || (byte < 0x20 && byte != '\n' && byte != '\t') || byte == 0x7F) {
      AppendEscaped(byte, out);
      ++at;
      continue;
    }
    out.append(text.substr(at, length));
    at += length;
  }
  return out;
}

std::string ShortName(std::string_view text, std::size_t max_bytes) {
  std::string shown = Printable(text);
  if (shown.size() <= max_bytes) return shown;
  shown.resize(BoundaryAtOrBefore(shown, max_bytes));
  return shown + kEllipsis + SizeNote(text.size());
}

std::string BoundedText(std::string_view text, std::size_t max_bytes) {
  std::string shown = Printable(text);
  if (shown.size() <= max_bytes) return shown;
  const std::string marker =
      std::string(" ") + kEllipsis + SizeNote(text.size()) + " " + kEllipsis + " ";
  if (max_bytes < 3 * marker.size()) return ShortName(text, max_bytes);
  const std::size_t keep = max_bytes - marker.size();
  const std::size_t head = BoundaryAtOrBefore(shown, keep - keep / 3);
  std::size_t tail = shown.size() - keep / 3;
  while (tail < shown.size() && IsContinuation(shown[tail])) ++tail;
  return shown.substr(0, head) + marker + shown.substr(tail);
}

}  // namespace kurmet::server

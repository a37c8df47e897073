// What an error quotes of a request: bounded and printable. A client controls the names,
// paths, spec fields, profile text and YAML it sends, and an error message (and its
// ErrorInfo) that repeated them whole could overflow the status trailer (gRPC's 8 KiB
// metadata limit turns the answer into RESOURCE_EXHAUSTED), carry invalid UTF-8 into a
// proto3 string (its reader then refuses the whole status) or control bytes into the log.
// Every message the service sends goes through these (server/status_details.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace kurmet::server {

/// How many bytes of a name (an operation's, a job's) an error quotes.
inline constexpr std::size_t kNameShown = 64;
/// The longest error message sent: several spec problems fit. The trailer carries it twice
/// (grpc-message, percent-encoded: up to 3 bytes a byte; grpc-status-details-bin, base64:
/// 4 for 3), beside the ErrorInfo's few metadata values, and stays below gRPC's 8 KiB.
inline constexpr std::size_t kMessageLimit = 1024;
/// The longest value of an ErrorInfo metadata entry (a field path, a problem).
inline constexpr std::size_t kMetadataLimit = 512;

/// text made printable (see Printable), then cut to its first max_bytes bytes (at a
/// character boundary) followed by "… (N bytes)", N the size of text: for a name.
std::string ShortName(std::string_view text, std::size_t max_bytes = kNameShown);

/// text made printable, and when longer than max_bytes its beginning and its end kept
/// around "… (N bytes) …": for a message, whose field comes first and whose allowed
/// values come last ("spec.jump.launch: 'xxxx… (20031 bytes) …' is not one of drop, ...").
std::string BoundedText(std::string_view text, std::size_t max_bytes = kMessageLimit);

/// Valid UTF-8 and no control bytes: each byte of an invalid UTF-8 sequence and each
/// control character other than newline and tab written as \xNN (NUL as \x00).
std::string Printable(std::string_view text);

}  // namespace kurmet::server

// Small text helpers for messages and reports.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace heli {

// "a, b, c" (for "expected one of: ..." messages and lists in reports).
std::string JoinNames(const std::vector<std::string>& names);

// Shortest decimal text that reads back to exactly `value` (deterministic; "nan").
std::string FormatDouble(double value);

// `value` with `precision` significant digits ("0.0463", "1.2e+03", "nan").
std::string FormatNumber(double value, int precision = 4);

// The 64-bit FNV-1a hash of `text`: fingerprints of inputs (a campaign's files and
// specification), the same on every machine.
std::uint64_t Fnv1a64(const std::string& text);

// The byte offset of the first byte of `text` that does not start a valid UTF-8 sequence
// (overlong forms, surrogates and code points beyond U+10FFFF are invalid, as JSON writers
// require), or std::string::npos if all of it is valid.
std::size_t FirstInvalidUtf8(const std::string& text);

// `text` with every byte that is not part of a valid UTF-8 sequence replaced by '?'.
std::string Utf8Sanitized(const std::string& text);

// The offset of the first control byte of `text` (U+0000-U+001F and DEL, tab, line feed
// and carriage return excepted), or std::string::npos: a value read as text holds none.
std::size_t FirstControlByte(const std::string& text);

// `text` as a message quotes file content: control bytes (tab and line feed too) and bytes
// that are not UTF-8 written as \xNN, so that a NUL does not cut the message short and a
// terminal shows what the file holds.  Every reader quoting names or values of a file uses it.
std::string PrintableText(const std::string& text);

}  // namespace heli

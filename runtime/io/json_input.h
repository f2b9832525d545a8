// Reading JSON input files.  Every JSON file the toolchain reads (a campaign's manifest
// campaign.json for --resume and campaign-merge, a frequency-response file for freq-fit) is
// parsed here, stricter than nlohmann-json alone: a key given twice in one object (nlohmann
// keeps the last silently), nesting deeper than kMaxJsonDepth and a control character in a
// string ("\u0000") are errors besides nlohmann's own (a number beyond a double, 1e400), as are a directory ("PATH: is
// a directory, not a JSON file") and a file larger than kMaxJsonFileBytes.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace heli {

// Arrays and objects nest at most this deep (a frequency-response file nests 3 levels).
constexpr int kMaxJsonDepth = 64;
// The largest JSON file read [bytes].
constexpr std::uintmax_t kMaxJsonFileBytes = 64u << 20;

// The JSON document of the file at `path`, a `kind` file ("frequency-response",
// "campaign manifest"); throws InputError "PATH: not a KIND file (...)" naming the key.
nlohmann::ordered_json LoadJsonFile(const std::string& path, const std::string& kind);

}  // namespace heli

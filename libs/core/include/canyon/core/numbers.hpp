#pragma once
// Strict number parsing for fixed-column text formats (RINEX, SP3, almanacs).
// std::from_chars is locale-independent and reports trailing garbage, unlike strtod/atof.

#include <optional>
#include <string>
#include <string_view>

namespace canyon {

// Trims ASCII blanks on both ends.
std::string_view trim(std::string_view text);

// Parses a whole field as a double; FORTRAN 'D' exponents are accepted. Leading/trailing blanks
// are ignored. Returns nullopt for an empty field or anything that is not entirely a number.
std::optional<double> parse_double(std::string_view field);
std::optional<long> parse_long(std::string_view field);

// A field value as an int (truncated toward zero, as a cast), or nullopt when it is not finite
// or outside int's range: casting such a double is undefined behaviour (found by fuzzing).
std::optional<int> to_int(double value);
std::optional<int> to_int(long value);

// `%.*g` text of a number: digits = 17 round-trips a double exactly, 15 reads as written.
std::string format_g(double value, int digits = 17);

// Column slice that tolerates short lines: returns the part of [pos, pos+len) inside the line.
std::string_view column(std::string_view line, std::size_t pos, std::size_t len);

}  // namespace canyon

#pragma once
// Escaping text for XML and HTML documents canyon writes (QGIS projects, the HTML report).

#include <string>
#include <string_view>

namespace canyon {

// Replaces & < > " ' by entities: safe in element text and in double- or single-quoted
// attribute values.
std::string escape_markup(std::string_view text);

}  // namespace canyon

#pragma once
// Enumerated settings spelled once: each enum's spellings are one table, from which parsing,
// printing, the list of choices in messages and the CLI's checks all derive (PDAL's habit of
// turning option text into typed values once, in initialize()). Nothing downstream compares
// strings.
//
//   enum class Fruit { Apple, Pear };
//   inline constexpr std::array<Choice<Fruit>, 2> kFruits{{{Fruit::Apple, "apple"}, ...}};
//   parse_choice(kFruits, "pear") -> Fruit::Pear; spelling(kFruits, Fruit::Pear) -> "pear";
//   choices_text(kFruits) -> "apple, pear"

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace canyon {

template <class E>
struct Choice {
  E value;
  std::string_view text;
};

template <class E, std::size_t N>
std::optional<E> parse_choice(const std::array<Choice<E>, N>& table, std::string_view text) {
  for (const Choice<E>& c : table)
    if (c.text == text) return c.value;
  return std::nullopt;
}

template <class E, std::size_t N>
std::string_view spelling(const std::array<Choice<E>, N>& table, E value) {
  for (const Choice<E>& c : table)
    if (c.value == value) return c.text;
  throw std::logic_error("an enumerator without a spelling");
}

// "p50, p95, mean, max": for messages.
template <class E, std::size_t N>
std::string choices_text(const std::array<Choice<E>, N>& table) {
  std::string out;
  for (const Choice<E>& c : table) (out += out.empty() ? "" : ", ") += c.text;
  return out;
}

// 'expected "p50", "p95", "mean" or "max"': for a file's key (TOML strings are quoted).
template <class E, std::size_t N>
std::string expected_choices(const std::array<Choice<E>, N>& table) {
  std::string out = "expected ";
  for (std::size_t i = 0; i < N; ++i)
    (out += i == 0 ? "" : i + 1 == N ? " or " : ", ") += "\"" + std::string(table[i].text) + "\"";
  return out;
}

// The spellings as strings: for CLI::IsMember.
template <class E, std::size_t N>
std::vector<std::string> choice_names(const std::array<Choice<E>, N>& table) {
  std::vector<std::string> out;
  for (const Choice<E>& c : table) out.emplace_back(c.text);
  return out;
}

// parse_choice(), or std::invalid_argument "unknown WHAT 'text' (a, b, c)".
template <class E, std::size_t N>
E require_choice(const std::array<Choice<E>, N>& table, std::string_view text,
                 std::string_view what) {
  if (auto v = parse_choice(table, text)) return *v;
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(text) + "' (" +
                              choices_text(table) + ")");
}

}  // namespace canyon

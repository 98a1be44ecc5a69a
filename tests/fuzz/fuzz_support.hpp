// What every fuzz target checks: parsing arbitrary bytes throws nothing but
// rfm::Error, and a model that parses is written and read back to the same
// numbers (the writers must accept whatever the readers accept).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rfm/model/rfm_model.hpp"
#include "rfm/util/error.hpp"

namespace rfm::fuzz {

inline bool same_numbers(const RfmModel& a, const RfmModel& b) {
  const Normalization &x = a.norm, &y = b.norm;
  return x.line_off == y.line_off && x.samp_off == y.samp_off && x.lat_off == y.lat_off &&
         x.lon_off == y.lon_off && x.height_off == y.height_off && x.line_scale == y.line_scale &&
         x.samp_scale == y.samp_scale && x.lat_scale == y.lat_scale && x.lon_scale == y.lon_scale &&
         x.height_scale == y.height_scale && a.line_num == b.line_num && a.line_den == b.line_den &&
         a.samp_num == b.samp_num && a.samp_den == b.samp_den;
}

/// Runs parse(text); when it succeeds, checks write(model) parses back to the
/// same numbers. Aborts (a finding) on any other outcome.
template <typename Parse, typename Write>
void check(const std::uint8_t* data, std::size_t size, Parse parse, Write write) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  RfmModel model;
  try {
    model = parse(text);
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) std::abort();  // an error must say something
    return;
  }
  const RfmModel back = parse(write(model));  // must not throw
  if (!same_numbers(model, back)) std::abort();
}

/// For readers without a writer of their own format: parse(text) may throw
/// rfm::Error only; a model it gives is written as rfm-model JSON (`write`)
/// and read back (`reparse`) to the same numbers.
template <typename Parse, typename Write, typename Reparse>
void check_via(const std::uint8_t* data, std::size_t size, Parse parse, Write write,
               Reparse reparse) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  RfmModel model;
  try {
    model = parse(text);
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) std::abort();
    return;
  }
  const RfmModel back = reparse(write(model));  // must not throw
  if (!same_numbers(model, back)) std::abort();
}

/// Runs f(): it may throw rfm::Error (with a message) and nothing else; any
/// other exception leaves this function and libFuzzer reports it.
template <typename F>
void only_rfm_errors(F f) {
  try {
    f();
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
}

}  // namespace rfm::fuzz

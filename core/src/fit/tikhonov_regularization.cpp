#include "rfm/fit/tikhonov_regularization.hpp"

#include <sstream>

#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

Regularization regularization_from_string(const std::string& text) {
  if (text == "none") return Regularization::none();
  if (text == "auto") return Regularization::automatic();
  const std::optional<double> v = parse_double(text);
  if (!v || *v < 0.0)
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("FitOptions.regularization"),
                "expected 'none', 'auto' or a number >= 0, found '" + text + "'");
  return Regularization::fixed(*v);
}

std::string to_string(const Regularization& r) {
  switch (r.mode) {
    case Regularization::Mode::None:
      return "none";
    case Regularization::Mode::Auto:
      return "auto";
    case Regularization::Mode::Fixed: {
      std::ostringstream os;
      os.precision(17);
      os << r.lambda;
      return os.str();
    }
  }
  return "none";
}

}  // namespace rfm

#include "rfm/fit/fit_job_json.hpp"

#include <sstream>

#include "rfm/util/json_text.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {
namespace {

std::string json_list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + json_quoted(items[i]);
  return s + "]";
}

std::string err_rand_json(const RfmModel& model) {
  return model.err_rand >= 0 ? format_double(model.err_rand) : "null";
}

}  // namespace

std::string sensor_fit_image_json(const SensorFitImage& image) {
  std::ostringstream os;
  os << "{\n\"name\": " << json_quoted(image.title)
     << ",\n\"outputs\": " << json_list(image.outputs) << ",\n\"order\": " << image.chosen.order
     << ",\n\"denominator\": \"" << to_string(image.chosen.denominator)
     << "\",\n\"err_rand_m\": " << err_rand_json(image.model) << ",\n\"inverse_check_m\": "
     << (image.inverse_check ? "{\"rms\": " + format_double(image.inverse_check->rms_m) +
                                   ", \"max\": " + format_double(image.inverse_check->max_m) + "}"
                             : std::string("null"))
     << ",\n\"report\": " << image.report_json << "}";
  return os.str();
}

std::string gcp_fit_job_json(const GcpFitJobResult& r, const std::vector<std::string>& outputs) {
  std::ostringstream os;
  os << "{\n\"outputs\": " << json_list(outputs) << ",\n\"order\": " << r.fit.report.order
     << ",\n\"denominator\": \"" << to_string(r.fit.report.denominator)
     << "\",\n\"err_rand_m\": " << err_rand_json(r.fit.model) << ",\n\"report\": " << r.report_json
     << "}";
  return os.str();
}

}  // namespace rfm

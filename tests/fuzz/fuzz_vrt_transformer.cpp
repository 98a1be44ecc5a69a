// The plugin's deserializers: any XML a warped VRT can hold, handed to GDAL's
// transformer deserialization as a VRT would be. Every value is validated
// and no exception leaves a GDAL callback: the only outcomes are a
// transformer or a failure (with a CPLError). The first <RFMTransformer> and
// <RFMApproxTransformer> are read directly (rfm::Error only), outside GDAL,
// and the whole tree goes through GDAL when the <RFMTransformer> is valid:
// GDAL 3.6.2's GenImgProj deserializer leaks its half-built handle when its
// source transformer fails (tests/fuzz/lsan.supp).
#include <cpl_error.h>
#include <cpl_minixml.h>
#include <gdal.h>
#include <gdal_alg.h>

#include <cstring>

#include "fuzz_support.hpp"
#include "rfm/gdal/gdal_rfm_transformer.hpp"

namespace {
void quiet(CPLErr, CPLErrorNum, const char*) {}

const CPLXMLNode* find_element(const CPLXMLNode* n, const char* name) {
  for (; n; n = n->psNext) {
    if (n->eType != CXT_Element) continue;
    if (std::strcmp(n->pszValue, name) == 0) return n;
    if (const CPLXMLNode* c = find_element(n->psChild, name)) return c;
  }
  return nullptr;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    GDALAllRegister();
    rfm::gdal::register_deserializers();
    CPLSetErrorHandler(quiet);
    return true;
  }();
  (void)ready;
  const std::string text(reinterpret_cast<const char*>(data), size);
  CPLXMLNode* tree = CPLParseXMLString(text.c_str());
  if (!tree) return 0;
  // The first element: <RFMApproxTransformer>, <RFMTransformer> or any
  // transformer GDAL knows that nests them (GenImgProjTransformer).
  CPLXMLNode* node = tree;
  while (node && node->eType != CXT_Element) node = node->psNext;
  bool rfm_valid = true;
  if (const CPLXMLNode* r = find_element(tree, rfm::gdal::kTransformerElement))
    rfm::fuzz::only_rfm_errors([&] {
      rfm_valid = false;
      rfm::gdal::deserialize(r);
      rfm_valid = true;
    });
  if (const CPLXMLNode* a = find_element(tree, rfm::gdal::kApproxElement))
    rfm::fuzz::only_rfm_errors([&] { rfm::gdal::deserialize_approx_options(a); });
  // Through GDAL only when rfm's element is valid: GDAL 3.6.2's GenImgProj
  // deserializer leaks its handle when the nested source transformer fails.
  if (node && rfm_valid) {
    GDALTransformerFunc func = nullptr;
    void* arg = nullptr;
    if (GDALDeserializeTransformer(node, &func, &arg) == CE_None && arg) {
      // A few points through it, both ways, as a warp would.
      double x[3] = {0.5, 1.5, 2.5}, y[3] = {0.5, 0.5, 0.5}, z[3] = {0, 0, 0};
      int ok[3] = {0, 0, 0};
      func(arg, TRUE, 3, x, y, z, ok);
      func(arg, FALSE, 3, x, y, z, ok);
      GDALDestroyTransformer(arg);
    }
  }
  CPLDestroyXMLNode(tree);
  return 0;
}

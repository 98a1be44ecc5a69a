// rfm/util.hpp: the front door of the util layer. Errors, locale-independent numbers, atomic
// files, geodesy, vectors, JSON strings: the services every other layer of rfm uses.
#pragma once

#include "rfm/util/atomic_file.hpp"
#include "rfm/util/distinct_files.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"
#include "rfm/util/json_text.hpp"
#include "rfm/util/metres_per_degree.hpp"
#include "rfm/util/number_text.hpp"
#include "rfm/util/temporary_files.hpp"
#include "rfm/util/text.hpp"
#include "rfm/util/vec3.hpp"

// rfm/fit.hpp: the front door of the fit layer. Fitting RFMs (Gong & Zhang 2003):
// terrain-independent points, the least-squares solver, GCP fits, refinement, reports,
// and the jobs of rfm fit and rfm refine (sensor_fit, gcp_fit_job, refine_job).
#pragma once

#include "rfm/fit/fit_job_json.hpp"
#include "rfm/fit/fit_normalization.hpp"
#include "rfm/fit/fit_report.hpp"
#include "rfm/fit/fit_requirements.hpp"
#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/fit/gcp_fit.hpp"
#include "rfm/fit/gcp_fit_job.hpp"
#include "rfm/fit/gcp_source.hpp"
#include "rfm/fit/refine_job.hpp"
#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/rpc_refinement.hpp"
#include "rfm/fit/sensor_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/fit/tikhonov_regularization.hpp"

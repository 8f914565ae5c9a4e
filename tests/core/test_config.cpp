// Presets, validation and the parameter table.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "cfear/config.hpp"

using namespace cfear;

TEST_CASE("presets equal the published configurations", "[config]") {
  const auto c1 = preset("cfear-1");
  const auto c2 = preset("cfear-2", "cts350x");
  const auto c3 = preset("cfear-3");
  REQUIRE(c1);
  REQUIRE(c2);
  REQUIRE(c3);
  CHECK(c1->registration.cost == Cost::P2L);
  CHECK(c1->keyframes.window == 1);
  CHECK(c1->surface.resolution_m == 3.5);
  CHECK(c1->filter.k == 12);
  CHECK(c1->filter.z_min == 60.0);
  CHECK_FALSE(c1->surface.intensity_weighting);
  CHECK(c2->keyframes.window == 3);
  CHECK(c2->registration.cost == Cost::P2L);
  CHECK(c3->registration.cost == Cost::P2P);
  CHECK(c3->keyframes.window == 4);
  CHECK(c3->surface.resolution_m == 3.0);
  CHECK(c3->filter.k == 40);
  CHECK(c3->surface.intensity_weighting);
  for (const auto& c : {*c1, *c2, *c3}) {
    CHECK(c.filter.min_range_m == 2.5);
    CHECK(c.surface.downsample_factor == 1.0);
    CHECK(c.registration.loss == Loss::Huber);
    CHECK(c.registration.loss_scale == 0.1);
    CHECK(c.registration.prior_weight == 0.0);  // the papers' cost: no motion prior
    CHECK(c.registration.lock_information == 0.0);
    CHECK(c.registration.weighting == Weighting::Similarity);
    CHECK(c.keyframes.translation_m == 1.5);
    CHECK(c.keyframes.rotation_deg == 5.0);
    // As when their figures were established: iterate to convergence, extract again on refinement.
    CHECK(c.registration.function_tolerance == 1.0e-12);
    CHECK_FALSE(c.motion.refine_moves_points);
    CHECK(c.capacity.max_bins >= 3768);
    CHECK(c.capacity.max_points >= c.capacity.max_azimuths * c.filter.k);
    CHECK_FALSE(validate(c));
  }
  const auto m = preset("cfear-3", "cir204");
  REQUIRE(m);
  CHECK(m->filter.z_min == 70.0);
  CHECK(m->filter.k == 40);
  CHECK_FALSE(preset("cfear-9"));
  CHECK_FALSE(preset("cfear-1", "velodyne"));
  CHECK(preset_names().size() == 4);
  for (const auto name : preset_names()) CHECK(preset(name));
  CHECK_FALSE(validate(Config{}));
}

TEST_CASE("the cfeard preset is CFEAR-3's front end with k = 20, 10 keyframes, the P2D cost, Cauchy, 3 m radius not widened on the first pass, the prior and lock, the Doppler correction, and the speed work's shortcuts; the default", "[config]") {
  const auto ours = preset("cfeard");
  const auto c3 = preset("cfear-3");
  REQUIRE(ours);
  REQUIRE(c3);
  CHECK(preset_names().front() == "cfeard");
  CHECK(ours->registration.cost == Cost::P2D);
  CHECK(ours->registration.p2d_regularization == 0.01);
  CHECK(ours->registration.loss == Loss::Cauchy);
  CHECK(ours->registration.loss_scale == 0.316);
  CHECK(ours->registration.degenerate_eigenvalue == 10.0);
  CHECK(ours->registration.association_radius_m == 3.0);
  CHECK(ours->registration.prior_weight == 10.0);
  CHECK(ours->registration.lock_information == 20.0);
  CHECK(ours->filter.k == 20);
  CHECK(ours->keyframes.window == 10);
  CHECK_FALSE(ours->registration.widen_first_pass);
  CHECK(c3->registration.widen_first_pass);  // as the published presets' figures were established
  CHECK(c3->keyframes.window == 4);
  CHECK(ours->registration.function_tolerance == 1.0e-4);  // the speed work's two shortcuts
  CHECK(ours->motion.refine_moves_points);
  CHECK(c3->registration.association_radius_m == 2.0);  // the papers' radius
  CHECK(c3->filter.k == 40);
  CHECK(ours->sensor.doppler_s == 0.0478);  // the CTS350-X's chirp; the papers correct none
  CHECK(preset("cfeard", "cir204")->sensor.doppler_s == 0.049);
  for (const auto name : preset_names()) {
    if (name != "cfeard") CHECK(preset(name)->sensor.doppler_s == 0.0);
  }
  // Everything else is CFEAR-3's.
  Config same = *ours;
  same.registration.cost = c3->registration.cost;
  same.registration.loss = c3->registration.loss;
  same.registration.loss_scale = c3->registration.loss_scale;
  same.registration.p2d_regularization = c3->registration.p2d_regularization;
  same.registration.degenerate_eigenvalue = c3->registration.degenerate_eigenvalue;
  same.registration.association_radius_m = c3->registration.association_radius_m;
  same.registration.widen_first_pass = c3->registration.widen_first_pass;
  same.registration.prior_weight = c3->registration.prior_weight;
  same.registration.lock_information = c3->registration.lock_information;
  same.filter.k = c3->filter.k;
  same.keyframes.window = c3->keyframes.window;
  same.registration.function_tolerance = c3->registration.function_tolerance;
  same.motion.refine_moves_points = c3->motion.refine_moves_points;
  same.sensor.doppler_s = c3->sensor.doppler_s;
  same.capacity.max_points = c3->capacity.max_points;  // follows k
  for (const ParamInfo& p : parameters()) {
    INFO(p.name);
    CHECK(get_parameter(same, p.name) == get_parameter(*c3, p.name));
  }
  CHECK_FALSE(validate(*ours));
  // A default-constructed Config is the cfeard estimator (capacities and range gate aside).
  const Config plain{};
  for (const ParamInfo& p : parameters()) {
    if (p.name.starts_with("capacity.") || p.name == "filter.max_range_m") continue;
    INFO(p.name);
    CHECK(get_parameter(plain, p.name) == get_parameter(*ours, p.name));
  }
}

TEST_CASE("every table entry round-trips through set and get", "[config]") {
  std::set<std::string_view> names;
  for (const ParamInfo& p : parameters()) {
    INFO(p.name);
    CHECK(names.insert(p.name).second);  // unique
    CHECK(p.name.find('.') != std::string_view::npos);
    CHECK_FALSE(p.doc.empty());
    Config c;
    const auto original = get_parameter(c, p.name);
    REQUIRE(original);
    std::string value;
    switch (p.type) {
      case ParamType::Bool: value = *original == "true" ? "false" : "true"; break;
      case ParamType::UInt: value = std::to_string(std::stoul(*original) + 3); break;
      case ParamType::Double: value = "0.375"; break;
      case ParamType::Enum:
        REQUIRE(p.choices.size() >= 2);
        value = std::string(*original == p.choices[0] ? p.choices[1] : p.choices[0]);
        break;
    }
    REQUIRE_FALSE(set_parameter(c, p.name, value));
    CHECK(get_parameter(c, p.name) == value);
    REQUIRE_FALSE(set_parameter(c, p.name, *original));
    CHECK(get_parameter(c, p.name) == original);
  }
  CHECK(names.count("filter.k") == 1);
  CHECK(names.count("registration.cost") == 1);
  CHECK(names.count("keyframes.window") == 1);
  CHECK(names.count("sensor.clockwise") == 1);
}

TEST_CASE("set_parameter rejects bad text naming the key", "[config]") {
  Config c;
  auto e = set_parameter(c, "filter.k", "twelve");
  REQUIRE(e);
  CHECK(e->find("filter.k") != std::string::npos);
  CHECK(set_parameter(c, "filter.k", "-1"));
  CHECK(set_parameter(c, "filter.k", ""));
  CHECK(set_parameter(c, "filter.z_min", "6O"));
  CHECK(set_parameter(c, "sensor.clockwise", "maybe"));
  e = set_parameter(c, "registration.widen_first_pass", "perhaps");
  REQUIRE(e);
  CHECK(e->find("registration.widen_first_pass") != std::string::npos);
  CHECK_FALSE(c.registration.widen_first_pass);  // left as it was
  e = set_parameter(c, "registration.cost", "p2x");
  REQUIRE(e);
  CHECK(e->find("p2l") != std::string::npos);
  e = set_parameter(c, "no.such", "1");
  REQUIRE(e);
  CHECK(e->find("no.such") != std::string::npos);
  CHECK_FALSE(get_parameter(c, "no.such"));
  CHECK_FALSE(set_parameter(c, "registration.loss", "cauchy"));
  CHECK(c.registration.loss == Loss::Cauchy);
  CHECK_FALSE(set_parameter(c, "filter.z_min", "72.5"));
  CHECK(c.filter.z_min == 72.5);
}

TEST_CASE("validate names the offending parameter", "[config]") {
  const auto expect = [](Config c, const char* name) {
    const auto e = validate(c);
    REQUIRE(e);
    CHECK(e->rfind(name, 0) == 0);  // the message starts with the dotted name
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Config c;
  c.filter.z_min = nan;
  expect(c, "filter.z_min");
  c = {};
  c.filter.max_range_m = 1.0;  // below min_range
  expect(c, "filter.max_range_m");
  c = {};
  c.filter.k = 0;
  expect(c, "filter.k");
  c = {};
  c.surface.resolution_m = inf;
  expect(c, "surface.resolution_m");
  c = {};
  c.surface.resolution_m = -1.0;
  expect(c, "surface.resolution_m");
  c = {};
  c.surface.min_points = 2;
  expect(c, "surface.min_points");
  c = {};
  c.registration.loss_scale = 0.0;
  expect(c, "registration.loss_scale");
  c = {};
  c.registration.max_outer_passes = 2;  // below min 3
  expect(c, "registration.max_outer_passes");
  c = {};
  c.registration.cost = Cost::P2D;
  c.registration.p2d_regularization = 0.0;
  expect(c, "registration.p2d_regularization");
  c = {};
  c.registration.cost = static_cast<Cost>(7);
  expect(c, "registration.cost");
  c = {};
  c.keyframes.window = 65;
  expect(c, "keyframes.window");
  c = {};
  c.keyframes.rotation_deg = -inf;
  expect(c, "keyframes.rotation_deg");
  c = {};
  c.capacity.max_azimuths = 0;
  expect(c, "capacity.max_azimuths");
  c = {};
  c.sensor.doppler_s = 2.0;  // no radar's chirp
  expect(c, "sensor.doppler_s");
  c = {};
  c.sensor.doppler_s = nan;
  expect(c, "sensor.doppler_s");
  c = {};
  c.registration.normal_agreement_deg = 200.0;
  expect(c, "registration.normal_agreement_deg");
  c = {};
  c.registration.prior_weight = -1.0;
  expect(c, "registration.prior_weight");
  c = {};
  c.registration.lock_information = std::numeric_limits<double>::quiet_NaN();
  expect(c, "registration.lock_information");
  c = {};
  c.registration.line_condition = 0.5;  // below 1: every target would be a line
  expect(c, "registration.line_condition");
}

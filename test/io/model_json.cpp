#include <coart/io/model_json.hpp>
#include <coart/learn/learner.hpp>

#include "../learn/synthetic.hpp"

#include <doctest/doctest.h>

TEST_CASE("model_to_json: options, every order's tables and the blends") {
  const auto s = coart_test::make_synthetic(6, 200, 5, 0.01, 21);
  auto m = coart::learn<coart::TriphoneModel>({s.utterance}, {.shrink = 0.5});
  coart::ModelInfo::Blend b;
  b.method = coart::BlendMethod::linear;
  b.linear = true;
  m.info.blends.push_back(b);
  const nlohmann::json j = coart::model_to_json(m);
  CHECK(j["format"] == "coart model");
  CHECK(j["version"] == coart::model_file_version);
  CHECK(j["degree"] == 3);
  CHECK(j["max_order"] == 3);
  REQUIRE(j["orders"].size() == 2);
  CHECK(j["orders"][1]["order"] == 3);
  CHECK(j["orders"][0]["ngrams"].size() == m.table<2>().size());
  CHECK(j["orders"][1]["class_ngrams"].size() == m.class_table<3>().size());
  CHECK(j["orders"][0]["pooled"]["curves"].size() == 2);
  CHECK(!j.contains("key_shapes"));
  REQUIRE(j["blends"].size() == 1);
  CHECK(j["blends"][0] == coart::blend_to_json(b));
  CHECK(j["blends"][0]["linear"] == true);
}

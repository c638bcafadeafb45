// An experiment's `delivery:` section as the in-process runner reads it:
// trial::delivery_params_from_yaml of the file's `delivery` key (absent: the document itself),
// validated, and a few seeded draws of each hop.
#include "orcamesh/trial/delivery.hpp"
#include "yaml_harness.hpp"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const std::string text = fuzz::text_of(data, size);
  fuzz::expect_only_documented_errors([&] {
    const config::Node root = config::Node::parse(text, "fuzz.yaml");
    const auto section = root.is_map() ? root.optional_child("delivery") : std::nullopt;
    const trial::DeliveryParams p = trial::delivery_params_from_yaml(section ? *section : root);
    p.validate();
    trial::Delivery d(p, 1);
    for (const trial::Hop* h : {&p.image, &p.detections, &p.states, &p.command, &p.odometry, &p.preferred}) {
      if (!(d.delay(*h) >= 0.0)) std::abort();  // a validated hop never draws a negative or NaN delay
    }
  });
  return 0;
}

#include "orcamesh/liveview/live_readers.hpp"

#include <vector>

#include "orcamesh/mesh/reception.hpp"
#include "orcamesh/node/timing.hpp"
#include "orcamesh/observe/graph.hpp"
#include "orcamesh/wire/avoidance_status.hpp"
#include "orcamesh/wire/relative_states.hpp"
#include "orcamesh/wire/twist.hpp"
#include "orcamesh/wire/world.hpp"

namespace orcamesh::liveview {

namespace {

/// The reader's handlers: refuse what the stamp guard or the decoder refuses, or a sample of
/// `drone`'s topic that names another drone (`named` gives the name a sample carries, "" for
/// none); hand the decoded value to `apply` otherwise.
template <class Msg, class Decode, class Named, class Apply>
mesh::ReaderHandlers<Msg> handlers(std::string drone, Decode decode, Named named, Apply apply) {
  mesh::ReaderHandlers<Msg> h;
  auto guard = mesh::stamp_guard<Msg>(node::timing::kMaxStampAhead_s);
  h.validate = [guard, decode, named, drone](const Msg& m) -> std::optional<std::string> {
    if (auto bad = guard(m)) return bad;
    const std::string who = named(m);
    if (!who.empty() && who != drone) return "sample of rt/" + drone + " names " + who;
    const auto d = decode(m);
    if (!d.ok()) return d.reason();
    return std::nullopt;
  };
  h.on_sample = [decode, apply](const Msg& m, const mesh::SampleMeta&) {
    const auto d = decode(m);
    if (d.ok()) apply(d.value());
  };
  return h;
}

std::vector<observe::LiveBody> bodies_of(const wire::MocapSample& s) {
  std::vector<observe::LiveBody> out;
  for (std::size_t i = 0; i < s.frame.bodies.size(); ++i) {
    const auto& b = s.frame.bodies[i];
    out.push_back(observe::LiveBody{s.names[i], b.p_world_m, b.v_world_mps, geometry::yaw_of(b.q_world_body)});
  }
  return out;
}

}  // namespace

struct LiveReaders::Readers {
  mesh::Reader<orcamesh_msgs::msg::MocapFramePubSubType> mocap;
  std::vector<mesh::Reader<orcamesh_msgs::msg::RelativeStatesPubSubType>> estimates;
  std::vector<mesh::Reader<geometry_msgs::msg::TwistStampedPubSubType>> commands;
  std::vector<mesh::Reader<orcamesh_msgs::msg::AvoidanceStatusPubSubType>> decisions;
};

LiveReaders::LiveReaders(mesh::Participant& participant, observe::LiveScene& scene, std::mutex& scene_mutex)
    : participant_(participant), scene_(scene), scene_mutex_(scene_mutex), readers_(std::make_unique<Readers>()) {
  using Msg = orcamesh_msgs::msg::MocapFrame;
  const std::string world(mesh::topics::world);
  auto h = handlers<Msg>(
      world, [](const Msg& m) { return wire::decode_mocap(m); }, [](const Msg&) { return std::string(); },
      [this](const wire::MocapSample& s) {
        const auto bodies = bodies_of(s);
        std::lock_guard<std::mutex> lock(scene_mutex_);
        scene_.on_mocap(s.frame.stamp_s, bodies);
      });
  readers_->mocap = participant_.make_reader<orcamesh_msgs::msg::MocapFramePubSubType>(
      mesh::topics::mocap, mesh::QosKind::sensor, std::move(h), {}, mesh::topics::world);
  subscribed_.insert("rt/" + world + "/" + std::string(mesh::topics::mocap));
}

LiveReaders::~LiveReaders() { readers_.reset(); }

void LiveReaders::update() {
  const mesh::DiscoveryGraph g = participant_.discovery().snapshot();
  for (const mesh::DiscoveredEndpoint& e : g.endpoints) {
    std::string ns, rest;
    if (!e.is_writer || subscribed_.count(e.topic) || !observe::split_topic(e.topic, ns, rest)) continue;
    if (ns == mesh::topics::world) continue;
    if (rest == mesh::topics::relative_states || rest == mesh::topics::cmd_velocity ||
        rest == mesh::topics::avoidance_status) {
      subscribe(ns, rest);
      subscribed_.insert(e.topic);
    }
  }
}

namespace {

/// Adds to `into` a reader of `drone`'s `topic` with handlers(...) (best effort, no deadline).
template <class PubSub, class Decode, class Named, class Apply>
void add_reader(std::vector<mesh::Reader<PubSub>>& into, mesh::Participant& participant, const std::string& drone,
                const std::string& topic, Decode decode, Named named, Apply apply) {
  into.push_back(participant.make_reader<PubSub>(
      topic, mesh::QosKind::sensor, handlers<typename PubSub::type>(drone, decode, named, apply), {}, drone));
}

}  // namespace

void LiveReaders::subscribe(const std::string& drone, const std::string& topic) {
  using States = orcamesh_msgs::msg::RelativeStates;
  using Twist = geometry_msgs::msg::TwistStamped;
  using Status = orcamesh_msgs::msg::AvoidanceStatus;
  const auto unnamed = [](const auto&) { return std::string(); };
  if (topic == mesh::topics::relative_states) {
    add_reader(readers_->estimates, participant_, drone, topic, [](const States& m) { return wire::decode_snapshot(m); },
               [](const States& m) { return m.drone(); }, [this, drone](const estimation::Snapshot& s) {
                 std::lock_guard<std::mutex> lock(scene_mutex_);
                 scene_.on_estimates(drone, s);
               });
  } else if (topic == mesh::topics::cmd_velocity) {
    add_reader(readers_->commands, participant_, drone, topic, [](const Twist& m) { return wire::decode_command(m); },
               unnamed, [this, drone](const estimation::CommandSample& c) {
                 std::lock_guard<std::mutex> lock(scene_mutex_);
                 scene_.on_command(drone, c.stamp_s, c.v_world_mps);
               });
  } else {
    add_reader(readers_->decisions, participant_, drone, topic, [](const Status& m) { return wire::decode_status(m); },
               [](const Status& m) { return m.drone(); }, [this, drone](const avoidance::Decision& d) {
                 std::lock_guard<std::mutex> lock(scene_mutex_);
                 scene_.on_decision(drone, d);
               });
  }
}

std::uint64_t LiveReaders::rejected_samples() const {
  std::vector<mesh::EndpointStats> e{readers_->mocap.stats()};
  for (const auto& r : readers_->estimates) e.push_back(r.stats());
  for (const auto& r : readers_->commands) e.push_back(r.stats());
  for (const auto& r : readers_->decisions) e.push_back(r.stats());
  return mesh::rejected_samples(e);
}

std::size_t LiveReaders::readers() const {
  return 1 + readers_->estimates.size() + readers_->commands.size() + readers_->decisions.size();
}

}  // namespace orcamesh::liveview

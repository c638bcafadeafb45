#pragma once
// orcamesh mesh layer: the only code of the project that talks to Fast DDS.
//
// A service is a thin shell: one Participant from configuration, typed writers and readers on
// rt/<drone>/<topic>, reader callbacks that only hand samples over to one worker thread, and
// a clean shutdown on SIGINT/SIGTERM. Example (an avoidance-like shell):
//
//   #include "orcamesh/mesh/mesh.hpp"
//   namespace mesh = orcamesh::mesh;
//   using Twist = geometry_msgs::msg::TwistStamped;
//
//   int main(int argc, char** argv) {
//     CLI::App app{"avoidance: reads preferred_velocity, writes cmd_velocity"};
//     mesh::MeshOptions mesh_options;
//     mesh_options.add_to(app);                      // --config --domain --drone --discovery ...
//     CLI11_PARSE(app, argc, argv);
//     auto& stop = mesh::ShutdownSignal::install();  // before any thread starts
//     mesh::Participant participant(mesh_options.resolve(), "avoidance");   // throws on error
//
//     mesh::Latest<Twist> preferred;                 // hand-over slot
//     std::atomic<bool> pilot_lost{false};
//     mesh::ReaderHandlers<Twist> handlers;
//     handlers.on_sample = [&](const Twist& t, const mesh::SampleMeta&) { preferred.put(t); };
//     handlers.events.on_deadline_missed = [&](const mesh::DeadlineMissed&) { pilot_lost = true; };
//     mesh::EndpointOptions options;                // (designated initializers warn on GCC 12)
//     options.deadline_s = 0.2;                      // >= the writers' 0.1 s, see EndpointOptions
//     auto reader = participant.make_reader<geometry_msgs::msg::TwistStampedPubSubType>(
//         mesh::topics::preferred_velocity, mesh::QosKind::control, std::move(handlers), options);
//     auto writer = participant.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(
//         mesh::topics::cmd_velocity, mesh::QosKind::control);
//
//     while (!stop.requested()) {
//       std::optional<Twist> in = preferred.wait_take(std::chrono::milliseconds(50));
//       if (!in) continue;
//       Twist out = *in;                            // ... call the core here ...
//       writer.write(out);
//     }
//     return 0;                                     // RAII: reader, writer, participant
//   }
//
// Threads: handlers and events run on Fast DDS threads; everything else of this API is
// thread-safe. Errors: configuration errors throw std::invalid_argument or
// config::ConfigError naming the field; DDS refusals throw MeshError naming the entity.
// Ownership: Participant is a unique object; Writer/Reader are move-only handles that keep
// the DDS entities they need alive.

#include "orcamesh/mesh/config.hpp"
#include "orcamesh/mesh/discovery.hpp"
#include "orcamesh/mesh/events.hpp"
#include "orcamesh/mesh/handover.hpp"
#include "orcamesh/mesh/inbox.hpp"
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/mesh/participant.hpp"
#include "orcamesh/mesh/realtime.hpp"
#include "orcamesh/mesh/reception.hpp"
#include "orcamesh/mesh/ros_graph.hpp"
#include "orcamesh/mesh/shutdown.hpp"
#include "orcamesh/mesh/time.hpp"
#include "orcamesh/mesh/topics.hpp"
#include "orcamesh/mesh/validate.hpp"

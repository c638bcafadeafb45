#pragma once
// The one way a service's readers feed its worker thread: every sample that passed validation
// is copied into one BoundedQueue (the callback only hands it over and returns), and every
// deadline miss puts a wake-up there, so the worker's node looks at its own clock. Samples
// of all of a service's topics share the queue, in arrival order.
//
//   mesh::BoundedQueue<Input> inbox(256);
//   auto r = mesh::make_inbox_reader<OdomT>(participant, topics::odometry, QosKind::sensor, inbox,
//                                           /*deadline_s=*/0.2, Wake{});
// Input must be constructible from the message type and from the wake-up value.

#include <string_view>
#include <utility>

#include "orcamesh/mesh/handover.hpp"
#include "orcamesh/mesh/participant.hpp"

namespace orcamesh::mesh {

/// A reader of rt/<drone>/<topic> whose samples go into `inbox` as Input(sample) and whose
/// deadline misses (deadline_s > 0) go in as Input(wake). deadline_s 0: no wake-up, and the
/// kind's profile decides the deadline asked for (none for sensor and input). `inbox` must
/// outlive the reader.
/// Throws as Participant::make_reader.
template <class PubSubType, class Input, class WakeValue>
Reader<PubSubType> make_inbox_reader(Participant& participant, std::string_view topic, QosKind kind,
                                     BoundedQueue<Input>& inbox, double deadline_s, WakeValue wake,
                                     std::string_view ns = {}) {
  using Msg = typename PubSubType::type;
  ReaderHandlers<Msg> h;
  h.on_sample = [&inbox](const Msg& m, const SampleMeta&) { inbox.put(Input(m)); };
  if (deadline_s > 0.0) {
    h.events.on_deadline_missed = [&inbox, wake](const DeadlineMissed&) { inbox.put(Input(wake)); };
  }
  EndpointOptions opt;
  if (deadline_s > 0.0) opt.deadline_s = deadline_s;
  return participant.make_reader<PubSubType>(topic, kind, std::move(h), opt, ns);
}

}  // namespace orcamesh::mesh

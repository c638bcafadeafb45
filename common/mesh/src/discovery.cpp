#include "orcamesh/mesh/discovery.hpp"

#include <algorithm>

namespace orcamesh::mesh {

DiscoveryGraph DiscoveryObserver::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return graph_;
}

void DiscoveryObserver::set_callback(std::function<void(const DiscoveryEvent&)> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  callback_ = std::move(callback);
}

void DiscoveryObserver::apply(const DiscoveryEvent& event) {
  std::function<void(const DiscoveryEvent&)> cb;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& ps = graph_.participants;
    auto& es = graph_.endpoints;
    switch (event.kind) {
      case DiscoveryEvent::Kind::participant_added: {
        auto it = std::find_if(ps.begin(), ps.end(), [&](const DiscoveredParticipant& p) {
          return p.guid_prefix == event.participant.guid_prefix;
        });
        if (it == ps.end()) {
          ps.push_back(event.participant);
        } else {
          const bool local = it->local;
          *it = event.participant;
          it->local = it->local || local;
        }
        break;
      }
      case DiscoveryEvent::Kind::participant_removed: {
        const std::string& prefix = event.participant.guid_prefix;
        ps.erase(std::remove_if(ps.begin(), ps.end(),
                                [&](const DiscoveredParticipant& p) { return p.guid_prefix == prefix; }),
                 ps.end());
        es.erase(std::remove_if(es.begin(), es.end(),
                                [&](const DiscoveredEndpoint& e) {
                                  return e.participant_guid_prefix == prefix;
                                }),
                 es.end());
        break;
      }
      case DiscoveryEvent::Kind::endpoint_added: {
        auto it = std::find_if(es.begin(), es.end(), [&](const DiscoveredEndpoint& e) {
          return e.guid == event.endpoint.guid;
        });
        if (it == es.end()) {
          es.push_back(event.endpoint);
        } else {
          *it = event.endpoint;
        }
        break;
      }
      case DiscoveryEvent::Kind::endpoint_removed: {
        es.erase(std::remove_if(es.begin(), es.end(),
                                [&](const DiscoveredEndpoint& e) { return e.guid == event.endpoint.guid; }),
                 es.end());
        break;
      }
    }
    cb = callback_;
  }
  if (cb) cb(event);
}

}  // namespace orcamesh::mesh

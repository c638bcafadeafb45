#pragma once
// The type support every Reader and Writer registers: the generated PubSubType, with a
// deserialize that never throws and never leaves a half-read sample.
//
// Why: fastddsgen 2.3's deserialize catches only fastcdr's NotEnoughMemoryException. Bytes
// from another process that carry an unknown CDR encapsulation, or a boolean byte other than
// 0 or 1, make Fast CDR throw BadParamException through DataReader::take_next_sample into the
// reader's listener, and the process terminates (found by tests/fuzz). And Fast DDS 2.9 ignores
// deserialize's result: a truncated payload is taken as a valid sample whose fields are partly
// the previous sample's.
//
// So a payload that does not deserialize leaves a default-constructed sample, which every
// built-in check (validate.hpp) refuses (its frame_id, or MeshStats' drone, is empty): it is
// counted as rejected and never reaches the service.

#include <fastcdr/exceptions/Exception.h>
#include <fastrtps/rtps/common/SerializedPayload.h>

namespace orcamesh::mesh {

template <class PubSubType>
class CheckedPubSubType : public PubSubType {
 public:
  using type = typename PubSubType::type;

  /// False, with *data a default sample, for bytes that are not a sample of this type.
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      ok = false;
    }
    if (!ok) *static_cast<type*>(data) = type();
    return ok;
  }
};

}  // namespace orcamesh::mesh

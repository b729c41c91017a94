#include "vsplan/dds/participant.h"

namespace vsplan::dds {

DdsError MakeDdsError(const char* call, int code) {
  return DdsError{code, std::string(call) + ": " + dds_strretcode(code)};
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

std::string LoopbackConfigXml() {
  return "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>"
         "<Interfaces><NetworkInterface name=\"lo\" multicast=\"false\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
         "<Peers><Peer Address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";
}

DdsResult<Participant> Participant::Create(const DomainOptions& options) {
  Participant participant;
  participant.domain_id_ = options.domain_id;
  if (options.config_xml) {
    const dds_entity_t domain = dds_create_domain(options.domain_id, options.config_xml->c_str());
    // A domain this process already created (a second participant in one
    // test) keeps its configuration: not an error.
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) return MakeDdsError("dds_create_domain", domain);
    if (domain > 0) participant.domain_ = Entity(domain);
  }
  const dds_entity_t handle = dds_create_participant(options.domain_id, nullptr, nullptr);
  if (handle < 0) return MakeDdsError("dds_create_participant", handle);
  participant.participant_ = Entity(handle);
  return participant;
}

}  // namespace vsplan::dds

#pragma once
// A DDS domain participant with its configuration applied in code.
//
// Cyclone's default configuration multicasts discovery on the first
// non-loopback interface. Tests and demos therefore never run DDS without a
// configuration: DomainOptions::config_xml is applied with dds_create_domain
// before the participant is created (docs/dependencies.md §3.5), and
// LoopbackConfigXml() is the one that keeps everything on 127.0.0.1 (the
// same XML is deploy/cyclonedds-loopback.xml). Without config_xml the
// participant takes Cyclone's own configuration, i.e. the standard
// CYCLONEDDS_URI (production).
//
// Separate tests use separate domain ids (ports 7400 + 250 id) so that
// parallel runs do not hear each other.

#include <dds/dds.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "vsplan/dds/dds_result.h"

namespace vsplan::dds {

// Owns one Cyclone entity (dds_delete on destruction). Move-only.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity();

  dds_entity_t get() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

struct DomainOptions {
  std::uint32_t domain_id = 0;
  // Cyclone XML applied in code (LoopbackConfigXml() for tests and demos);
  // nullopt: Cyclone's own configuration (CYCLONEDDS_URI).
  std::optional<std::string> config_xml;
};

// Discovery and data on lo only, unicast to 127.0.0.1, up to 20 participants
// per host (ParticipantIndex auto).
std::string LoopbackConfigXml();

class Participant {
 public:
  static DdsResult<Participant> Create(const DomainOptions& options);

  dds_entity_t handle() const { return participant_.get(); }
  std::uint32_t domain_id() const { return domain_id_; }

 private:
  Participant() = default;
  // Destroyed in reverse order: the participant before the domain.
  Entity domain_;
  Entity participant_;
  std::uint32_t domain_id_ = 0;
};

}  // namespace vsplan::dds

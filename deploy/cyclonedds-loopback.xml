<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only: discovery and data on lo, unicast to
     127.0.0.1, up to 20 participants per host (docs/dependencies.md §3.5).
     For the demo and for tools that cannot apply a configuration in code
     (ddsperf):  CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds-loopback.xml
     vsplan-robot and vsplan's tests apply the same XML in code
     (vsplan::dds::LoopbackConfigXml, --dds-loopback). Production uses its
     own configuration through the standard CYCLONEDDS_URI. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

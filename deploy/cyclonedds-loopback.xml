<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS confined to the loopback interface, unicast discovery only:
     what the demo and the image use by default (CYCLONEDDS_URI). Production
     robots point CYCLONEDDS_URI at their own network configuration. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo" multicast="false"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer Address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

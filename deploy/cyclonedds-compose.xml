<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS between the containers of deploy/compose.yaml: unicast only
     (container networks rarely forward multicast), with the server as the
     one discovery peer, by its service name on the compose network. A robot
     announces itself to the server; a participant that hears a new peer's
     SPDP answers at the locators that peer announced, so the server needs
     no list of its robots, and a robot added to the cell needs no change
     here. Every robot must start after the server's name resolves
     (depends_on). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="server"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

# The Cyclone DDS configuration of the pods (CYCLONEDDS_URI points at it):
# the executor publishes tracking references to robots on the cell network.
# Robots are listed as unicast peers; multicast stays off, as it is unreliable
# across most pod networks. Replace the peer addresses with the cell's robots.
apiVersion: v1
kind: ConfigMap
metadata:
  name: vsplan-dds
  labels: {app.kubernetes.io/name: vsplan}
data:
  cyclonedds.xml: |
    <?xml version="1.0" encoding="UTF-8"?>
    <CycloneDDS xmlns="https://cdds.io/config">
      <Domain Id="any">
        <General>
          <AllowMulticast>false</AllowMulticast>
        </General>
        <Discovery>
          <ParticipantIndex>auto</ParticipantIndex>
          <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
          <Peers>
            <Peer Address="robot-1.cell.local"/>
          </Peers>
        </Discovery>
      </Domain>
    </CycloneDDS>

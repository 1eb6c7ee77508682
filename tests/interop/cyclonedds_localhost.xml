<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS on loopback only: no multicast, unicast discovery of peers on localhost. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers><Peer Address="localhost"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

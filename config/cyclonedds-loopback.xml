<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 on the loopback interface only: no multicast, unicast
     discovery to 127.0.0.1, one participant index per process (design.md §6).
     Every test, demo and CI run uses this (CYCLONEDDS_URI=file://...). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

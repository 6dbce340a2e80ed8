<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 on a field mesh (docs/deploy.md): the radio interface only, no
     multicast (mesh radios drop or flood it), unicast discovery to every node's address.
     For a team: set the interface to the mesh radio's name (wlan1 here: wlan0 is the
     link to the drone's own Bebop) and list every node's address (ground station,
     each drone's companion computer) under Peers; the same file goes to every node.
     `cinemesh run --mesh` fills this file in for its network namespaces (interface
     mesh0, their addresses). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="wlan1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <!-- A node cut off for longer than its lease is forgotten, and found again at the next
           announcement (30 s by default): announce every second. -->
      <SPDPInterval>1 s</SPDPInterval>
      <Peers>
        <Peer address="10.42.0.1"/>
        <Peer address="10.42.0.10"/>
        <Peer address="10.42.0.11"/>
        <Peer address="10.42.0.12"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- A writer backs its heartbeats off (up to 8 s) while a reader does not answer:
           a drone cut off for seconds would then wait as long for what it missed once
           its link is back. Keep them within 100 ms. -->
      <HeartbeatInterval min="5 ms" minsched="20 ms" max="100 ms">100 ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>

<?xml version="1.0" encoding="UTF-8"?>
<!-- AutoDrone's Cyclone DDS configuration: all traffic on loopback, unicast to
     127.0.0.1 only. Every AutoDrone program uses it when CYCLONEDDS_URI is
     unset; to use it from another program (or ROS 2 with rmw_cyclonedds_cpp):
       export CYCLONEDDS_URI=file://$PWD/idl/cyclonedds.xml -->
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
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

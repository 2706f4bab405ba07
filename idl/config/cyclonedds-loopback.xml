<!-- Cyclone DDS on one host over loopback only (lo has no MULTICAST flag on these machines:
     unicast discovery to 127.0.0.1, up to 20 participants). Used by the quick start and the
     tests; point CYCLONEDDS_URI at it: CYCLONEDDS_URI=file:///path/cyclonedds-loopback.xml -->
<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">
  <General><Interfaces><NetworkInterface name="lo"/></Interfaces>
           <AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex>
             <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
             <Peers><Peer address="127.0.0.1"/></Peers></Discovery>
</Domain></CycloneDDS>

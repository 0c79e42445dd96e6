<?xml version="1.0" encoding="UTF-8"?>
<!--
  navint-controller's host: reads every frame's state; writes commands (small).
  Load it on that host with FASTRTPS_DEFAULT_PROFILES_FILE=deploy/profiles/roles/controller.xml (or with the
  program's profiles option). It sets the participant's transports and socket buffers for the role's
  traffic, shared memory for processes on the same host and UDP to the others, and the 2 s lease
  navint uses (said here, so a file that changes it is read as meant). Discovery: multicast on one
  LAN segment; through a server, set NAVINT_DISCOVERY_SERVER=ADDRESS:PORT as on every host (an
  address written here would be the same for every host, and is better kept in one variable).
  Linux caps socket buffers at net.core.wmem_max and rmem_max (about 200 kB unless raised, e.g.
  sysctl -w net.core.rmem_max=16777216): raise them on the host to get these.
  It changes no topic QoS (those are navint's own, overridable by name: ../qos_overrides.xml).
  Checked by tests/integration/test_profiles.cpp.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>navint_controller_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>navint_controller_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="navint_controller" is_default_profile="true">
      <rtps>
        <sendSocketBufferSize>1048576</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>navint_controller_shm</transport_id>
          <transport_id>navint_controller_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>

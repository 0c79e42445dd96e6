<?xml version="1.0" encoding="UTF-8"?>
<!--
  UDP only: Fast DDS's shared-memory transport off, so processes on one machine talk over the
  network as processes on different hosts do (the multi-host test runs each service in its own
  network namespace on one machine: shared memory would bypass the namespaces). Also right for
  hosts whose /dev/shm is small or shared with untrusted containers.
  Load it with FASTRTPS_DEFAULT_PROFILES_FILE=deploy/profiles/udp_only.xml (read when the first
  participant is made); it changes no QoS.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>navint_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="navint_udp_only" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>navint_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>

<?xml version="1.0" encoding="UTF-8"?>
<!--
  Example of overriding navint's in-code QoS profiles with Fast DDS XML (2.9 schema).

  navint looks up a <data_writer>/<data_reader> profile whose profile_name is the topic's profile
  name (navint/world/state, navint/alerts, ... see common/include/navint/dds/qos.hpp). When one
  exists it replaces the in-code QoS for that endpoint entirely, so state everything that matters.
  Use it with any navint program:
      FASTRTPS_DEFAULT_PROFILES_FILE=deploy/profiles/qos_overrides.xml navint run scenarios/harbour.json
  or  navint run --profiles deploy/profiles/qos_overrides.xml scenarios/harbour.json
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- A recorder that wants the last 30 frames of world state instead of only the newest one. -->
  <data_writer profile_name="navint/world/state">
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>30</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>30</max_samples>
        <max_instances>1</max_instances>
        <max_samples_per_instance>30</max_samples_per_instance>
        <allocated_samples>30</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="navint/world/state">
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>30</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>30</max_samples>
        <max_instances>1</max_instances>
        <max_samples_per_instance>30</max_samples_per_instance>
        <allocated_samples>30</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>
</profiles>

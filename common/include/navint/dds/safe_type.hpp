#pragma once
// The type support navint registers for its topic types: fastddsgen's, except that bytes which do
// not decode are refused instead of thrown. The generated deserialize catches only Fast CDR's
// "not enough memory"; any other decoding error (a boolean byte that is neither 0 nor 1, a bad
// string) escaped from inside a DataReader's take and ended the process — one malformed sample
// from any writer on the domain (found by tests/fuzz/fuzz_samples). Fast DDS drops a sample whose
// deserialize returns false.

#include <fastcdr/exceptions/Exception.h>
#include <fastrtps/rtps/common/SerializedPayload.h>

namespace navint::dds {

template <class Generated>
class SafeType : public Generated {
public:
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
        try {
            return Generated::deserialize(payload, data);
        } catch (const eprosima::fastcdr::exception::Exception&) {
            return false;
        }
    }
};

}  // namespace navint::dds

// CdrDecoder (cdr.hpp): the type support's deserialize() on a payload that borrows the bytes.
#include <afford/core/cdr.hpp>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

namespace afford {

CdrDecoder::CdrDecoder(const TypeSupport& type) : type_(type.make_topic_type()) {}

CdrDecoder::~CdrDecoder() = default;

bool CdrDecoder::decode(const uint8_t* cdr, std::size_t size, void* sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  // Borrowed, not copied (a cloud is megabytes); released before the payload's destructor frees.
  payload.data = const_cast<uint8_t*>(cdr);
  payload.length = static_cast<uint32_t>(size);
  payload.max_size = static_cast<uint32_t>(size);
  bool ok = false;
  try {
    ok = type_->deserialize(&payload, sample);
  } catch (const std::exception&) {
    ok = false;  // Fast CDR throws NotEnoughMemoryException on a truncated buffer
  }
  payload.data = nullptr;
  return ok;
}

}  // namespace afford

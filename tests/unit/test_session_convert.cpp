// The status' field list (hil_arm/status_fields.h) against hil.v3.StatusReply: every field
// the wire has comes through toProto(fromProto(...)) unchanged.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <string>

#include "hil/session/session_convert.h"

namespace hil {
namespace {

using google::protobuf::FieldDescriptor;

// Every field of the reply set to something other than its default.
v3::StatusReply everyFieldSet() {
  v3::StatusReply reply;
  const auto* d = reply.GetDescriptor();
  const auto* r = reply.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;  // errors, below
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_UINT32:
        r->SetUInt32(&reply, f, 100 + static_cast<uint32_t>(i));
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        r->SetUInt64(&reply, f, 1000 + static_cast<uint64_t>(i));
        break;
      case FieldDescriptor::CPPTYPE_INT64:
        r->SetInt64(&reply, f, -1000 - i);
        break;
      case FieldDescriptor::CPPTYPE_DOUBLE:
        r->SetDouble(&reply, f, 0.5 + i);
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        r->SetBool(&reply, f, true);
        break;
      case FieldDescriptor::CPPTYPE_STRING:
        r->SetString(&reply, f, std::string(f->name()) + " text");
        break;
      case FieldDescriptor::CPPTYPE_ENUM:
        r->SetEnumValue(&reply, f,
                        f->enum_type()->value(f->enum_type()->value_count() - 1)->number());
        break;
      default:
        ADD_FAILURE() << "StatusReply." << f->name() << ": no test value for its type";
    }
  }
  auto* e = reply.add_errors();
  e->set_code(v3::ERROR_CODE_MALFORMED);
  e->set_count(7);
  return reply;
}

TEST(SessionConvert, EveryStatusReplyFieldRoundTrips) {
  const v3::StatusReply sent = everyFieldSet();
  v3::StatusReply back;
  toProto(fromProto(sent), &back);
  std::string diff;
  google::protobuf::util::MessageDifferencer differ;
  differ.ReportDifferencesToString(&diff);
  EXPECT_TRUE(differ.Compare(sent, back)) << diff;
}

}  // namespace
}  // namespace hil

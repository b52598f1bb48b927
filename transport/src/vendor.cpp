#include "mitl/transport/vendor.hpp"

namespace mitl::transport {

bool vendor_available(Vendor v) {
#ifdef MITL_HAVE_CYCLONE
  (void)v;
  return true;
#else
  return v == Vendor::FastDds;
#endif
}

}  // namespace mitl::transport

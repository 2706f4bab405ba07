# isa::client: the C++ client library (DDS and the IDL only).

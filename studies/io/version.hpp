#pragma once
namespace clutchopt {
inline constexpr const char* kVersion = "0.1.0";
}

#include "vn/sim/command_prompt.h"

namespace vn::sim {

PromptAnswer CommandPrompt::answer(std::string_view, const PromptContext&, std::span<char>) const { return {}; }

}  // namespace vn::sim

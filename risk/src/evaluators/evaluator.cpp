#include "riskplan/risk/evaluators/evaluator.hpp"

#include "riskplan/core/enum_names.hpp"

namespace riskplan {

constexpr EnumName<ShelteringModel> kShelteringModelNames[] = {
    {ShelteringModel::none, "none"},
    {ShelteringModel::linear, "linear"},
    {ShelteringModel::fatality_001, "fatality_001"},
};

std::string_view to_string(ShelteringModel model) {
  return enum_name(model, kShelteringModelNames);
}

ShelteringModel parse_sheltering_model(std::string_view text) {
  return parse_enum(text, kShelteringModelNames, "sheltering model");
}

}  // namespace riskplan

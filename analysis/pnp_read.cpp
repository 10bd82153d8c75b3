// pnp_read: load a JARP PNML file with Petri Net Plans' own C++ loader and print what it read.
//
// Built against the PNP library sources (not part of this project); see docs/planning.md,
// "PNP's own reader". Usage: pnp_read NET.pnml [MAX_STEPS]
//
// The loader is PNP's XMLPnpPlanInstantiator::loadFromPNML, filling a PnpPlan. Then the plan
// is started (its initial marking) and played by PNP's own firing rule while exactly one
// transition is enabled (guards are not evaluated: there are no actions to ask), up to
// MAX_STEPS (default 100000). Output, one tab-separated line each:
//   plan        NAME
//   place       ID  NAME  INITIAL_MARKING  FUNCTION  GOAL_MARKING  FAIL_MARKING
//   transition  ID  NAME  GUARD  FUNCTIONS (space-separated)
//   arc         SOURCE_ID  TARGET_ID  WEIGHT
//   fired       TRANSITION_ID           (each step played)
//   stop        N_ENABLED               (why the play stopped: 0 dead, >1 a choice)
//   marked      PLACE_ID  TOKENS        (the final marking, places with tokens)
//   goal        0|1                     (PNP's isInGoalState at the end)
// Exit status 0; 1 when the file cannot be loaded (PNP's message on stderr).

#include <pnp/pnp_plan.h>
#include <pnp/basic_plan/xml_plan_instantiator.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using namespace PetriNetPlans;

namespace {

// PnpPlan keeps its nodes and arcs protected: this subclass reads them and plays the net.
class ReadPlan : public PnpPlan {
public:
    ReadPlan() : PnpPlan(nullptr, nullptr, "unnamed") {}

    void printNet() const {
        std::cout << "plan\t" << getPlanName() << "\n";
        for (const PnpPlace* p : places)
            std::cout << "place\t" << p->nodeId << "\t" << p->pnmlString << "\t" << p->initialMarking << "\t"
                      << p->functionToCall << "\t" << p->goalMarking << "\t" << p->failMarking << "\n";
        for (const PnpTransition* t : transitions) {
            std::cout << "transition\t" << t->nodeId << "\t" << t->pnmlString << "\t" << t->guardCondition << "\t";
            for (std::size_t k = 0; k < t->functionsToCall.size(); ++k)
                std::cout << (k ? " " : "") << t->functionsToCall[k];
            std::cout << "\n";
        }
        for (const auto& in : inputPlaces)
            std::cout << "arc\t" << in.second.p->nodeId << "\t" << in.first->nodeId << "\t" << in.second.weight << "\n";
        for (const auto& out : outputPlaces)
            std::cout << "arc\t" << out.first->nodeId << "\t" << out.second.p->nodeId << "\t" << out.second.weight
                      << "\n";
    }

    void play(long maxSteps) {
        resetInitialMarking();
        typedef PetriNet<PnpPlace, PnpTransition> Net;
        std::set<PnpTransition*> enabled = Net::getAllEnabledTransitions();
        for (long step = 0; step < maxSteps && enabled.size() == 1; ++step) {
            PnpTransition* t = *enabled.begin();
            fire(t);
            std::cout << "fired\t" << t->nodeId << "\n";
            enabled = Net::getAllEnabledTransitions();
        }
        std::cout << "stop\t" << enabled.size() << "\n";
        for (const PnpPlace* p : places)
            if (p->currentMarking)
                std::cout << "marked\t" << p->nodeId << "\t" << p->currentMarking << "\n";
        std::cout << "goal\t" << (isInGoalState() ? 1 : 0) << "\n";
    }
};

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::cerr << "usage: pnp_read NET.pnml [MAX_STEPS]\n";
        return 2;
    }
    long maxSteps = argc == 3 ? std::atol(argv[2]) : 100000;
    ReadPlan plan;
    XMLPnpPlanInstantiator loader;
    try {
        loader.loadFromPNML(argv[1], &plan);
    } catch (const std::exception& error) {
        std::cerr << "pnp_read: " << argv[1] << ": " << error.what() << "\n";
        return 1;
    }
    plan.printNet();
    plan.play(maxSteps);
    return 0;
}

// LcsnSpotNoise: makes the lcsn shader library available to materials as
// /Plugin/LcsnSpotNoise/Private/lcsn.ush (docs/integrations/unreal.md).
#pragma once

#include "CoreMinimal.h"
#include "Modules/ModuleInterface.h"

class FLcsnSpotNoiseModule : public IModuleInterface
{
public:
	/** Maps <plugin>/Shaders to the virtual shader path /Plugin/LcsnSpotNoise. */
	virtual void StartupModule() override;
	virtual void ShutdownModule() override;
};

// The module's only job: the shader directory mapping. It must run before shaders compile, hence
// "LoadingPhase": "PostConfigInit" in LcsnSpotNoise.uplugin.
#include "LcsnSpotNoiseModule.h"

#include "Interfaces/IPluginManager.h"
#include "Misc/Paths.h"
#include "Modules/ModuleManager.h"
#include "ShaderCore.h"

#define LOCTEXT_NAMESPACE "FLcsnSpotNoiseModule"

void FLcsnSpotNoiseModule::StartupModule()
{
	TSharedPtr<IPlugin> Plugin = IPluginManager::Get().FindPlugin(TEXT("LcsnSpotNoise"));
	check(Plugin.IsValid());
	const FString ShaderDir = FPaths::Combine(Plugin->GetBaseDir(), TEXT("Shaders"));
	AddShaderSourceDirectoryMapping(TEXT("/Plugin/LcsnSpotNoise"), ShaderDir);
}

void FLcsnSpotNoiseModule::ShutdownModule()
{
}

#undef LOCTEXT_NAMESPACE

IMPLEMENT_MODULE(FLcsnSpotNoiseModule, LcsnSpotNoise)

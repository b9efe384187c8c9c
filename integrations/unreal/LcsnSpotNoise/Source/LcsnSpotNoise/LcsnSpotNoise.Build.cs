// LcsnSpotNoise runtime module: only maps the plugin's Shaders/ folder (see LcsnSpotNoiseModule.cpp).
using UnrealBuildTool;

public class LcsnSpotNoise : ModuleRules
{
	public LcsnSpotNoise(ReadOnlyTargetRules Target) : base(Target)
	{
		PCHUsage = PCHUsageMode.UseExplicitOrSharedPCHs;
		PublicDependencyModuleNames.AddRange(new string[] { "Core" });
		PrivateDependencyModuleNames.AddRange(new string[] { "Projects", "RenderCore" });
	}
}

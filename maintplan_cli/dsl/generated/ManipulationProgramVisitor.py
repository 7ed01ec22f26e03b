# Generated from ManipulationProgram.g4 by ANTLR 4.13.2
from antlr4 import *
if "." in __name__:
    from .ManipulationProgramParser import ManipulationProgramParser
else:
    from ManipulationProgramParser import ManipulationProgramParser

# This class defines a complete generic visitor for a parse tree produced by ManipulationProgramParser.

class ManipulationProgramVisitor(ParseTreeVisitor):

    # Visit a parse tree produced by ManipulationProgramParser#program.
    def visitProgram(self, ctx:ManipulationProgramParser.ProgramContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#header.
    def visitHeader(self, ctx:ManipulationProgramParser.HeaderContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#fileItem.
    def visitFileItem(self, ctx:ManipulationProgramParser.FileItemContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#robotItem.
    def visitRobotItem(self, ctx:ManipulationProgramParser.RobotItemContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#targetItem.
    def visitTargetItem(self, ctx:ManipulationProgramParser.TargetItemContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#unitsItem.
    def visitUnitsItem(self, ctx:ManipulationProgramParser.UnitsItemContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#toolDecl.
    def visitToolDecl(self, ctx:ManipulationProgramParser.ToolDeclContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#poseDecl.
    def visitPoseDecl(self, ctx:ManipulationProgramParser.PoseDeclContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#pathDecl.
    def visitPathDecl(self, ctx:ManipulationProgramParser.PathDeclContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#statement.
    def visitStatement(self, ctx:ManipulationProgramParser.StatementContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#primitive.
    def visitPrimitive(self, ctx:ManipulationProgramParser.PrimitiveContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#carrying.
    def visitCarrying(self, ctx:ManipulationProgramParser.CarryingContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#motion.
    def visitMotion(self, ctx:ManipulationProgramParser.MotionContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#scalarParam.
    def visitScalarParam(self, ctx:ManipulationProgramParser.ScalarParamContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#alongParam.
    def visitAlongParam(self, ctx:ManipulationProgramParser.AlongParamContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#transition.
    def visitTransition(self, ctx:ManipulationProgramParser.TransitionContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#sdofTerm.
    def visitSdofTerm(self, ctx:ManipulationProgramParser.SdofTermContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#guard.
    def visitGuard(self, ctx:ManipulationProgramParser.GuardContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#retry.
    def visitRetry(self, ctx:ManipulationProgramParser.RetryContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#abort.
    def visitAbort(self, ctx:ManipulationProgramParser.AbortContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#block.
    def visitBlock(self, ctx:ManipulationProgramParser.BlockContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#vector.
    def visitVector(self, ctx:ManipulationProgramParser.VectorContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#name.
    def visitName(self, ctx:ManipulationProgramParser.NameContext):
        return self.visitChildren(ctx)


    # Visit a parse tree produced by ManipulationProgramParser#frame.
    def visitFrame(self, ctx:ManipulationProgramParser.FrameContext):
        return self.visitChildren(ctx)



del ManipulationProgramParser